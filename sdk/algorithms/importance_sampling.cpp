#include "pois/algorithms/importance_sampling.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "pois/algorithms/log_sum_exp.hpp"

namespace pois::estimators {

Estimator parse_estimator(std::string_view name) {
  if (name == "is") return Estimator::importance_sampling;
  if (name == "sn") return Estimator::self_normalized;
  throw std::invalid_argument("unknown estimator '" + std::string(name) + "' (expected \"is\" or \"sn\")");
}

namespace {
// e_i = exp(l_i - m) into `out` with m = max_i l_i; returns m, and the sum of the e_i in
// `sum`. One exp per sample: this runs in every surrogate evaluation.
double shifted_exponentials(const Eigen::Ref<const Eigen::VectorXd>& l, Eigen::Ref<Eigen::VectorXd> out,
                            double& sum) {
  const double m = l.maxCoeff();
  sum = 0.0;
  if (!std::isfinite(m)) {
    // All -inf (no weight), or a +inf/NaN weight: let the caller's result carry it.
    const double fill = std::isnan(m) || m > 0.0 ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    out.setConstant(fill);
    sum = fill;
    return m;
  }
  for (Eigen::Index i = 0; i < l.size(); ++i) sum += out(i) = std::exp(l(i) - m);
  return m;
}
}  // namespace

double importance_sampling(const Eigen::Ref<const Eigen::VectorXd>& log_weights,
                           const Eigen::Ref<const Eigen::VectorXd>& values,
                           Eigen::Ref<Eigen::VectorXd> coefficients) {
  const Eigen::Index n = log_weights.size();
  if (n == 0) return 0.0;
  double sum = 0.0;
  const double m = shifted_exponentials(log_weights, coefficients, sum);
  // J = exp(m)/N sum_i e_i f_i; an overflowing exp(m) gives +-inf (a rollback), not inf * 0.
  const double scale = std::exp(m - std::log(static_cast<double>(n)));
  double j = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double ef = coefficients(i) * values(i);
    j += ef;
    coefficients(i) = scale * ef;
  }
  return scale * j;
}

double self_normalized(const Eigen::Ref<const Eigen::VectorXd>& log_weights,
                       const Eigen::Ref<const Eigen::VectorXd>& values,
                       Eigen::Ref<Eigen::VectorXd> coefficients) {
  const Eigen::Index n = log_weights.size();
  if (n == 0) return 0.0;
  double sum = 0.0;
  shifted_exponentials(log_weights, coefficients, sum);
  coefficients /= sum;
  const double j = coefficients.dot(values);
  for (Eigen::Index i = 0; i < n; ++i) coefficients(i) *= values(i) - j;
  return j;
}

double estimate(Estimator which, const Eigen::Ref<const Eigen::VectorXd>& log_weights,
                const Eigen::Ref<const Eigen::VectorXd>& values, Eigen::Ref<Eigen::VectorXd> coefficients) {
  return which == Estimator::importance_sampling ? importance_sampling(log_weights, values, coefficients)
                                                 : self_normalized(log_weights, values, coefficients);
}

double effective_sample_size(const Eigen::Ref<const Eigen::VectorXd>& log_weights) {
  return std::exp(2.0 * log_sum_exp(log_weights) - log_sum_exp(log_weights, 2.0));
}

double effective_sample_size(const Eigen::Ref<const Eigen::VectorXd>& log_weights, double scale,
                             Eigen::Ref<Eigen::VectorXd> coefficients) {
  const double lse1 = log_sum_exp(log_weights), lse2 = log_sum_exp(log_weights, 2.0);
  const double ess = std::exp(2.0 * lse1 - lse2);
  const double k = 2.0 * ess * scale;
  for (Eigen::Index i = 0; i < log_weights.size(); ++i)
    coefficients(i) += k * (std::exp(log_weights(i) - lse1) - std::exp(2.0 * log_weights(i) - lse2));
  return ess;
}

}  // namespace pois::estimators
