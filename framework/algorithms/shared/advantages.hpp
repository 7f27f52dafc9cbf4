// Per-step quantities along the episodes of a batch: time steps, returns-to-go and
// generalised advantage estimation (Schulman et al. 2016), shared by the baselines.
#pragma once

#include <Eigen/Core>

#include <cstdint>

#include "pois/value_function.hpp"
#include "sampling/batch.hpp"

namespace pois {

// out(k) = the step index of column k within its episode (0, 1, ...).
void episode_time_steps(const Batch& batch, Eigen::VectorXd& out);

// out(k) = sum_{j >= k} gamma^{j-k} r_j within column k's episode.
void returns_to_go(const Batch& batch, double gamma, Eigen::VectorXd& out);

// out(k) = sum_{l >= 0} (gamma lambda)^l delta_{k+l} within the episode, with
// delta_k = r_k + gamma V_{k+1} - V_k and V = 0 after an episode's last step (rllab's
// convention; the value functions see the time step, so they can learn V near the
// horizon). `values` are V at every column.
void generalized_advantages(const Batch& batch, const Eigen::VectorXd& values, double gamma, double lambda,
                            Eigen::VectorXd& out);

// x = (x - mean) / (std + 1e-8), the advantage normalisation of rllab and OpenAI baselines.
void standardize(Eigen::VectorXd& x);

// The critic's part of an actor-critic update, in rllab's order: V at every column from
// the fit of earlier batches, advantages by GAE(gamma, lambda) (standardised when asked),
// then the critic refitted on the returns-to-go with Rng::derive(seed, iteration, 0,
// critic_stream).
struct CriticBuffers {
  Eigen::VectorXd time_steps, values, advantages, targets;
};
void critic_advantages(ValueFunction& critic, const Batch& batch, double gamma, double lambda, bool normalize,
                       std::uint64_t seed, std::uint64_t iteration, CriticBuffers& out);

}  // namespace pois
