// Per-step quantities along the episodes of a batch: time steps, returns-to-go and
// generalised advantage estimation (Schulman et al. 2016), shared by the baselines.
// Each is computed over the episodes whose steps this process holds
// ([batch.local_first, batch.local_end()): every episode outside a distributed run); the
// other ranks' columns of the output are NaN, so reading one poisons what it touches.
#pragma once

#include <Eigen/Core>

#include <cstdint>

#include "pois/algorithms/block_sums.hpp"
#include "pois/batch.hpp"
#include "pois/component.hpp"  // POIS_API
#include "pois/value_function.hpp"

namespace pois {

// out(k) = the step index of column k within its episode (0, 1, ...).
POIS_API void episode_time_steps(const Batch& batch, Eigen::VectorXd& out);

// out(k) = sum_{j >= k} gamma^{j-k} r_j within column k's episode.
POIS_API void returns_to_go(const Batch& batch, double gamma, Eigen::VectorXd& out);

// out(k) = sum_{l >= 0} (gamma lambda)^l delta_{k+l} within the episode, with
// delta_k = r_k + gamma V_{k+1} - V_k and V = 0 after an episode's last step (rllab's
// convention; the value functions see the time step, so they can learn V near the
// horizon). `values` are V at (at least this rank's) columns.
POIS_API void generalized_advantages(const Batch& batch, const Eigen::VectorXd& values, double gamma,
                                     double lambda, Eigen::VectorXd& out);

// x = (x - mean) / (std + 1e-8) over every column of the batch `sums` is laid out on (the
// advantage normalisation of rllab and OpenAI baselines); this rank's columns are
// rewritten. The mean and then the centred squares are block sums: the same bits for any
// number of ranks.
POIS_API void standardize(BlockSums& sums, Eigen::VectorXd& x);

// Whether x is finite at every column of the batch, the same answer on every rank.
POIS_API bool all_finite(BlockSums& sums, const Eigen::VectorXd& x);

// The critic's part of an actor-critic update, in rllab's order: V at this rank's columns
// from the fit of earlier batches, advantages by GAE(gamma, lambda) (standardised when
// asked), then the critic refitted on the returns-to-go with Rng::derive(seed, iteration,
// 0, critic_stream), its sums over the whole batch (algorithms/shared/value_fit.hpp).
// `sums` must be laid out on `batch`.
struct CriticBuffers {
  Eigen::VectorXd time_steps, values, advantages, targets;
};
POIS_API void critic_advantages(ValueFunction& critic, BlockSums& sums, const Batch& batch, double gamma,
                                double lambda, bool normalize, std::uint64_t seed, std::uint64_t iteration,
                                CriticBuffers& out);

}  // namespace pois
