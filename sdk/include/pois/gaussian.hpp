// The diagonal-gaussian family: [mean; log std] per column. Shared by the host (sampling,
// log-densities) and plugins so both compute the same numbers.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "pois/rng.hpp"

namespace pois::gaussian {

inline constexpr double half_log_two_pi = 0.91893853320467274178;  // 0.5 log(2 pi)

// log N(a; mean, diag(exp(2 log_std))) for one column of distribution parameters.
inline double log_density(const double* dist, const double* a, Eigen::Index dim) {
  double s = 0.0;
  for (Eigen::Index j = 0; j < dim; ++j) {
    const double ls = dist[dim + j];
    const double z = (a[j] - dist[j]) * std::exp(-ls);
    s += -0.5 * z * z - ls - half_log_two_pi;
  }
  return s;
}

// d log-density / d [mean; log std], scaled by c and added to grad (2 dim entries).
inline void add_log_density_gradient(const double* dist, const double* a, Eigen::Index dim, double c,
                                     double* grad) {
  for (Eigen::Index j = 0; j < dim; ++j) {
    const double inv_var = std::exp(-2.0 * dist[dim + j]);
    const double d = a[j] - dist[j];
    grad[j] += c * d * inv_var;
    grad[dim + j] += c * (d * d * inv_var - 1.0);
  }
}

// a = mean + std * N(0, I).
inline void sample(const double* dist, Eigen::Index dim, Rng& rng, double* a) {
  for (Eigen::Index j = 0; j < dim; ++j) a[j] = dist[j] + std::exp(dist[dim + j]) * rng.normal();
}

}  // namespace pois::gaussian
