#include "p_pois.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "pois/algorithms/importance_sampling.hpp"
#include "pois/algorithms/slots.hpp"

namespace pois {

const SettingsSchema<PoisSettings>& PPois::settings_schema() {
  static const SettingsSchema<PoisSettings> schema = pois_settings_schema(p_pois_defaults(), false);
  return schema;
}

AlgorithmSpec PPois::spec() {
  AlgorithmSpec a;
  a.behaviour = Behaviour::parameter_based;
  a.settings = settings_schema().params();
  a.slots = {slots::controller(), slots::hyperpolicy(),
             slots::divergence("renyi", "exact divergence of the hyperpolicy's family"),
             slots::step({Kind::step_rule, Kind::optimizer}, "parabolic", "offline step rule or optimizer")};
  return a;
}

namespace {
const PoisSettings& checked(const PoisSettings& s, const AlgorithmComponents& c) {
  check_pois_setup("p-pois", PPois::spec(), s, c);
  return s;
}
}  // namespace

PPoisSurrogate::PPoisSurrogate(ParameterDistribution& hyperpolicy, Divergence& divergence,
                               const PoisSettings& settings)
    : hyperpolicy_(hyperpolicy), divergence_(divergence), settings_(settings) {
  const auto s = static_cast<Eigen::Index>(hyperpolicy.distribution_size());
  behavioural_dist_.resize(s, 1);
  target_dist_.resize(s, 1);
  divergence_gradient_.resize(s, 1);
  divergence_value_.resize(1);
  upstream_.resize(s);
}

std::size_t PPoisSurrogate::dimension() const {
  return hyperpolicy_.parameter_count();
}

void PPoisSurrogate::prepare(const Eigen::VectorXd& rho, const Eigen::MatrixXd& thetas,
                             const Eigen::VectorXd& returns) {
  if (thetas.rows() != static_cast<Eigen::Index>(hyperpolicy_.dimension()) || thetas.cols() != returns.size())
    throw std::invalid_argument("p-pois: the batch's parameters must be parameter_dim x N with N returns");
  const Eigen::Index n = returns.size();
  thetas_ = &thetas;
  values_ = returns;
  if (settings_.center_returns && n > 0) values_.array() -= values_.mean();
  bound_ = Bound::make(settings_.bound, settings_.delta, values_);
  log_behavioural_.resize(n);
  hyperpolicy_.log_density(rho, thetas, log_behavioural_);
  hyperpolicy_.distribution(rho, behavioural_dist_.col(0));
  log_weights_.resize(n);
  natural_fallback_ = false;
  coefficients_.resize(n);
  total_coefficients_.resize(n);
}

bool PPoisSurrogate::compute(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) {
  const Eigen::MatrixXd& thetas = *thetas_;
  hyperpolicy_.log_density(x, thetas, log_weights_);
  log_weights_ -= log_behavioural_;
  out.estimate = estimators::estimate(settings_.estimator, log_weights_, values_, coefficients_);

  const bool gradients = what != Derivatives::value_only;
  hyperpolicy_.distribution(x, target_dist_.col(0));
  if (gradients)
    divergence_.evaluate_with_gradient(target_dist_, behavioural_dist_, divergence_value_,
                                       divergence_gradient_);
  else
    divergence_.evaluate(target_dist_, behavioural_dist_, divergence_value_);
  const double d2 = std::exp(divergence_value_(0));
  out.divergence = d2;

  const bool need_ess = bound_.uses_ess() || diagnostics_;
  last_ess_ = std::numeric_limits<double>::quiet_NaN();
  if (need_ess) last_ess_ = estimators::effective_sample_size(log_weights_);
  out.value = bound_.value(out.estimate, d2, last_ess_);
  if (!gradients) return true;

  const Eigen::Index p = x.size();
  // dL/dx = sum_i (c_i + dL/dESS dESS/dl_i) grad l_i + dL/dd2 d2 J_dist^T grad_p D_2.
  total_coefficients_ = coefficients_;
  if (bound_.uses_ess())
    estimators::effective_sample_size(log_weights_, bound_.ess_derivative(last_ess_), total_coefficients_);
  out.gradient.setZero(p);
  hyperpolicy_.log_density_gradient(x, thetas, total_coefficients_, out.gradient);
  if (bound_.uses_d2() && std::isfinite(d2)) {
    upstream_ = (bound_.d2_derivative(d2) * d2) * divergence_gradient_.col(0);
    hyperpolicy_.distribution_backward(x, upstream_, out.gradient);
  }
  if (what == Derivatives::value_gradient_and_parts) {
    out.estimate_gradient.setZero(p);
    hyperpolicy_.log_density_gradient(x, thetas, coefficients_, out.estimate_gradient);
    out.divergence_gradient.setZero(p);
    if (std::isfinite(d2)) {
      upstream_ = d2 * divergence_gradient_.col(0);
      hyperpolicy_.distribution_backward(x, upstream_, out.divergence_gradient);
    }
  }
  return true;
}

void PPoisSurrogate::direction(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& out) {
  out.resize(g.size());
  if (settings_.natural_gradient) {
    if (hyperpolicy_.natural_direction(x, g, out)) return;
    natural_fallback_ = true;
  }
  out = g;
}

PPois::PPois(const Params& settings, const AlgorithmComponents& components)
    : PPois(settings_schema().read(settings), components) {}

PPois::PPois(const PoisSettings& settings, const AlgorithmComponents& components)
    : settings_(checked(settings, components)),
      components_(components),
      surrogate_(*components.hyperpolicy, *components.divergence, settings_) {
  set_parameters(components.initial_parameters);
}

void PPois::set_parameters(const Eigen::VectorXd& x) {
  if (x.size() != static_cast<Eigen::Index>(components_.hyperpolicy->parameter_count()))
    throw std::invalid_argument("p-pois: rho has " + std::to_string(x.size()) + " entries, the hyperpolicy " +
                                std::to_string(components_.hyperpolicy->parameter_count()));
  rho_ = x;
}

IterationReport PPois::update(const Batch& batch) {
  IterationReport report;
  if (batch.episodes() == 0) {
    report.events.push_back("empty batch; parameters unchanged");
    return report;
  }
  surrogate_.prepare(rho_, batch.parameters, batch.returns);
  const PhaseLimits limits{settings_.max_offline_iterations, settings_.gradient_tolerance,
                           settings_.improvement_tolerance};
  rho_ = run_offline_phase(surrogate_, components_.step_rule, components_.optimizer, rho_, limits, report);
  if (surrogate_.natural_fallback())
    report.events.push_back("hyperpolicy has no closed-form Fisher; the plain gradient was used");
  return report;
}

}  // namespace pois
