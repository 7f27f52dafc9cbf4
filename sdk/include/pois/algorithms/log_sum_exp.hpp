// Log-sum-exp and normalised weights, the numerics under every importance weight.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace pois::estimators {

// log sum_i exp(scale * x_i), shifted by the maximum so nothing overflows. -inf when x is
// empty or every entry is -inf; +inf if any entry is +inf; NaN propagates.
inline double log_sum_exp(const Eigen::Ref<const Eigen::VectorXd>& x, double scale = 1.0) {
  const Eigen::Index n = x.size();
  double m = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double v = scale * x(i);
    if (std::isnan(v)) return v;
    if (v > m) m = v;
  }
  if (!std::isfinite(m)) return m;
  double s = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) s += std::exp(scale * x(i) - m);
  return m + std::log(s);
}

// out_i = exp(scale * x_i - LSE(scale * x)), sums to 1; returns the LSE. Finite whenever the
// x_i are finite, however large. Divides by the shifted sum rather than subtracting the
// LSE, which would lose the low bits of log(sum) next to a large maximum.
inline double normalized_weights(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out,
                                 double scale = 1.0) {
  const Eigen::Index n = x.size();
  double m = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) m = std::max(m, scale * x(i));
  if (!std::isfinite(m) || std::isnan((scale * x).sum())) {
    const double lse = log_sum_exp(x, scale);
    for (Eigen::Index i = 0; i < n; ++i) out(i) = std::exp(scale * x(i) - lse);
    return lse;
  }
  double s = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) s += out(i) = std::exp(scale * x(i) - m);
  out /= s;
  return m + std::log(s);
}

}  // namespace pois::estimators
