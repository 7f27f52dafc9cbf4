// One iteration's trajectories in flat, reused buffers. Episodes are stored in episode
// order whatever thread collected them, so everything computed from a batch is
// independent of the thread count.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pois {

struct Batch {
  // Per step, all episodes back to back (episode i: columns [offsets[i], offsets[i+1])).
  Eigen::MatrixXd observations;      // observation_dim x T: the state each action was taken in
  Eigen::MatrixXd actions;           // action_dim x T: actions as the policy produced them (unclipped)
  Eigen::VectorXd rewards;           // T
  std::vector<std::size_t> offsets;  // N + 1
  // Per episode.
  Eigen::MatrixXd parameters;  // parameter_dim x N: theta_i (parameter-based methods), else empty
  Eigen::VectorXd returns;     // sum_t gamma^t r_t
  Eigen::VectorXd undiscounted_returns;
  std::vector<std::uint8_t> terminated;  // 1: ended by the task, 0: cut at the horizon
  // The episodes [local_first, local_last) whose steps this process holds: all of them,
  // except in a distributed run whose algorithm keeps the steps on the ranks that sampled
  // them (Algorithm::distribute; distributed/batch_layout.hpp). There the other episodes'
  // columns of observations, actions and rewards are quiet NaN; offsets and the
  // per-episode arrays always cover every episode.
  std::size_t local_first = 0, local_last = static_cast<std::size_t>(-1);

  std::size_t episodes() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t timesteps() const { return offsets.empty() ? 0 : offsets.back(); }
  std::size_t length(std::size_t i) const { return offsets[i + 1] - offsets[i]; }
  std::size_t local_end() const { return local_last < episodes() ? local_last : episodes(); }
};

}  // namespace pois
