// Batches built by hand from toy problems, for algorithm tests without the sampler.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <pois/component.hpp>
#include <pois/gaussian.hpp>
#include <pois/rng.hpp>

#include "diagonal_gaussian.hpp"
#include "linear_policy.hpp"
#include "pois/batch.hpp"
#include "spaces.hpp"

namespace pois::testing {

inline gaussian_plugin::DiagonalGaussian make_hyperpolicy(std::size_t dim, bool learn_std = true) {
  Params p = Params::defaults(gaussian_plugin::DiagonalGaussian::schema());
  p.set("learn_std", learn_std);
  Context c;
  c.parameter_dim = dim;
  return gaussian_plugin::DiagonalGaussian(p, c);
}

inline Params linear_policy_params(bool bias) {
  Params p = Params::defaults(gaussian_plugin::LinearPolicy::schema());
  p.set("bias", bias);
  return p;
}

inline gaussian_plugin::LinearPolicy make_policy(std::size_t obs, std::size_t act, bool bias = false) {
  return gaussian_plugin::LinearPolicy(linear_policy_params(bias), spaces(obs, act));
}

// P-POIS: theta_i ~ nu_rho, R_i = reward(theta_i) + noise * N(0, 1).
inline Batch parameter_batch(const ParameterDistribution& nu, const Eigen::VectorXd& rho, int n,
                             const std::function<double(const Eigen::VectorXd&)>& reward, double noise,
                             Rng& rng) {
  Batch b;
  const auto d = static_cast<Eigen::Index>(nu.dimension());
  b.parameters.resize(d, n);
  b.returns.resize(n);
  b.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i) {
    nu.sample(rho, rng, b.parameters.col(i));
    b.returns(i) = reward(b.parameters.col(i)) + noise * rng.normal();
  }
  b.undiscounted_returns = b.returns;
  b.terminated.assign(static_cast<std::size_t>(n), 1);
  return b;
}

// A-POIS: episode i has length 1 + (i % horizon); states s_t ~ N(0, I) independently,
// a_t ~ pi_theta(.|s_t), r_t = -|a_t - K s_t|^2, R_i = sum_t r_t.
inline Batch action_batch(ActionPolicy& policy, const Eigen::VectorXd& theta, const Eigen::MatrixXd& gain,
                          int n, int horizon, Rng& rng) {
  Batch b;
  const Eigen::Index s_dim = gain.cols(), a_dim = gain.rows();
  b.offsets.assign(1, 0);
  for (int i = 0; i < n; ++i)
    b.offsets.push_back(b.offsets.back() + 1 + static_cast<std::size_t>(i % horizon));
  const auto t = static_cast<Eigen::Index>(b.offsets.back());
  b.observations.resize(s_dim, t);
  for (Eigen::Index k = 0; k < b.observations.size(); ++k) b.observations.data()[k] = rng.normal();
  Eigen::MatrixXd dist(2 * a_dim, t);
  policy.forward(theta, b.observations, dist);
  b.actions.resize(a_dim, t);
  b.rewards.resize(t);
  for (Eigen::Index k = 0; k < t; ++k) {
    gaussian::sample(dist.col(k).data(), a_dim, rng, b.actions.col(k).data());
    b.rewards(k) = -(b.actions.col(k) - gain * b.observations.col(k)).squaredNorm();
  }
  b.returns.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto lo = static_cast<Eigen::Index>(b.offsets[static_cast<std::size_t>(i)]);
    const auto hi = static_cast<Eigen::Index>(b.offsets[static_cast<std::size_t>(i) + 1]);
    b.returns(i) = b.rewards.segment(lo, hi - lo).sum();
  }
  b.undiscounted_returns = b.returns;
  b.terminated.assign(static_cast<std::size_t>(n), 0);
  return b;
}

}  // namespace pois::testing
