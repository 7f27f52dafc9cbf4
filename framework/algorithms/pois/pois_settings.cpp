#include "algorithms/pois/pois_settings.hpp"

#include <string>

namespace pois {

PoisSettings p_pois_defaults() {
  PoisSettings s;
  s.estimator = estimators::Estimator::self_normalized;
  s.center_returns = false;
  s.max_offline_iterations = 100;
  s.natural_gradient = true;
  return s;
}

PoisSettings a_pois_defaults() {
  PoisSettings s;
  s.estimator = estimators::Estimator::importance_sampling;
  s.center_returns = true;
  s.max_offline_iterations = 10;
  s.natural_gradient = false;
  return s;
}

ParamSchema pois_schema(const PoisSettings& d, bool estimated_fisher) {
  ParamSchema s;
  s.real("delta", d.delta, "confidence of the bound: lambda = M sqrt((1-delta)/delta)")
      .range(0.0, 1.0, true, true)
      .choice("bound", std::string(bound_name(d.bound)), {"J", "max-d2", "std-d2", "max-ess", "std-ess"},
              "surrogate: plain estimate, or estimate minus a d2 or ESS penalty scaled by max|R| or std(R)")
      .choice("estimator", d.estimator == estimators::Estimator::importance_sampling ? "is" : "sn",
              {"is", "sn"}, "importance sampling (unbiased) or self-normalised (bounded)")
      .boolean("center_returns", d.center_returns, "subtract the batch mean return first")
      .integer("max_offline_iterations", d.max_offline_iterations, "offline steps per batch at most")
      .at_least(1)
      .real("gradient_tolerance", d.gradient_tolerance, "stop when sqrt(g^T G^-1 g) falls below this")
      .at_least(0.0)
      .real("improvement_tolerance", d.improvement_tolerance, "stop when a step improves the bound less")
      .at_least(0.0)
      .boolean("natural_gradient", d.natural_gradient,
               estimated_fisher ? "precondition with the estimated Fisher (conjugate gradient)"
                                : "precondition with the hyperpolicy's exact Fisher");
  if (estimated_fisher) {
    s.real("fisher_damping", d.fisher_damping, "ridge added to the estimated Fisher").greater_than(0.0);
    s.integer("cg_iterations", d.cg_iterations, "conjugate-gradient iterations for F^-1 g").at_least(1);
  }
  return s;
}

PoisSettings read_pois_settings(const Params& p, const PoisSettings& d) {
  PoisSettings s = d;
  if (p.contains("delta")) s.delta = p.real("delta");
  if (p.contains("bound")) s.bound = parse_bound(p.string("bound"));
  if (p.contains("estimator")) s.estimator = estimators::parse_estimator(p.string("estimator"));
  if (p.contains("center_returns")) s.center_returns = p.boolean("center_returns");
  if (p.contains("max_offline_iterations"))
    s.max_offline_iterations = static_cast<int>(p.integer("max_offline_iterations"));
  if (p.contains("gradient_tolerance")) s.gradient_tolerance = p.real("gradient_tolerance");
  if (p.contains("improvement_tolerance")) s.improvement_tolerance = p.real("improvement_tolerance");
  if (p.contains("natural_gradient")) s.natural_gradient = p.boolean("natural_gradient");
  if (p.contains("fisher_damping")) s.fisher_damping = p.real("fisher_damping");
  if (p.contains("cg_iterations")) s.cg_iterations = static_cast<int>(p.integer("cg_iterations"));
  return s;
}

}  // namespace pois
