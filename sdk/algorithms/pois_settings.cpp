#include "pois/algorithms/pois_settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "pois/algorithms/validate_components.hpp"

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

SettingsSchema<PoisSettings> pois_settings_schema(const PoisSettings& d, bool estimated_fisher) {
  using S = PoisSettings;
  using estimators::Estimator;
  SettingsSchema<PoisSettings> s(d);
  s.real("delta", &S::delta, "confidence of the bound: lambda = M sqrt((1-delta)/delta)")
      .range(0.0, 1.0, true, true)
      .check([](const S& v) -> std::string {
        if (std::isfinite(std::sqrt((1.0 - v.delta) / v.delta))) return {};
        return "makes the penalty weight sqrt((1-delta)/delta) infinite, got " + format_real(v.delta) +
               " (use delta >= 1e-300)";
      })
      .choice("bound", &S::bound,
              {{"J", BoundKind::plain},
               {"max-d2", BoundKind::max_d2},
               {"std-d2", BoundKind::std_d2},
               {"max-ess", BoundKind::max_ess},
               {"std-ess", BoundKind::std_ess}},
              "surrogate: plain estimate, or estimate minus a d2 or ESS penalty scaled by max|R| or std(R)")
      .choice("estimator", &S::estimator,
              {{"is", Estimator::importance_sampling}, {"sn", Estimator::self_normalized}},
              "importance sampling (unbiased) or self-normalised (bounded)")
      .boolean("center_returns", &S::center_returns, "subtract the batch mean return first")
      .integer("max_offline_iterations", &S::max_offline_iterations, "offline steps per batch at most")
      .range(1, 1e6)
      .real("gradient_tolerance", &S::gradient_tolerance, "stop when sqrt(g^T G^-1 g) falls below this")
      .at_least(0.0)
      .real("improvement_tolerance", &S::improvement_tolerance, "stop when a step improves the bound less")
      .at_least(0.0)
      .boolean("natural_gradient", &S::natural_gradient,
               estimated_fisher ? "precondition with the estimated Fisher (conjugate gradient)"
                                : "precondition with the hyperpolicy's exact Fisher");
  if (estimated_fisher) {
    s.real("fisher_damping", &S::fisher_damping, "ridge added to the estimated Fisher").greater_than(0.0);
    s.integer("cg_iterations", &S::cg_iterations, "conjugate-gradient iterations for F^-1 g").range(1, 1e4);
  }
  return s;
}

ParamSchema pois_schema(const PoisSettings& d, bool estimated_fisher) {
  return pois_settings_schema(d, estimated_fisher).params();
}

PoisSettings read_pois_settings(const Params& p, const PoisSettings& d) {
  return pois_settings_schema(d, true).read(p);
}

void check_pois_setup(const std::string& name, const AlgorithmSpec& spec, const PoisSettings& s,
                      const AlgorithmComponents& c) {
  validate_components(name, spec, c);
  if (!(s.delta > 0.0 && s.delta < 1.0)) throw std::invalid_argument(name + ": delta must be in (0, 1)");
  const bool needs_d2 = s.bound == BoundKind::max_d2 || s.bound == BoundKind::std_d2;
  if (needs_d2 && c.divergence->order() != 2.0)
    throw std::invalid_argument(name + ": bound '" + std::string(bound_name(s.bound)) +
                                "' needs a Renyi divergence of order 2 (d2), the divergence has order " +
                                format_real(c.divergence->order()));
}

}  // namespace pois
