// A value function's fit driven in one process over a batch held whole, with the host's
// arithmetic (pois/value_function.hpp): every round's sum is the blocks' partial sums added
// in block order. For a plugin's own tests and tools; the host runs its own driver over the
// blocks of a (possibly distributed) batch, which gives the same bits for the same blocks.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "pois/rng.hpp"
#include "pois/value_function.hpp"

namespace pois {

// The current round's sum over the T columns of (observations, time_steps, targets), cut
// into blocks at `block_starts` (ascending column indices, the first 0; block k is
// [start k, start k+1), the last ends at T): each block's members of the round reach
// add_partial in one call, and the partials are added in block order. What fit_in_blocks
// hands to finish_round; check tools compare block layouts with it.
inline Eigen::VectorXd round_sum_in_blocks(ValueFunction& critic, const FitRound& round,
                                           const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                           const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                                           const Eigen::Ref<const Eigen::VectorXd>& targets,
                                           std::span<const Eigen::Index> block_starts) {
  const Eigen::Index t = observations.cols();
  if (time_steps.size() != t || targets.size() != t)
    throw std::invalid_argument("fit_in_blocks: observations, time steps and targets differ in length");
  if (block_starts.empty() || block_starts.front() != 0 ||
      !std::is_sorted(block_starts.begin(), block_starts.end()) || block_starts.back() > t)
    throw std::invalid_argument("fit_in_blocks: block starts must ascend from 0 to at most T");
  std::vector<Eigen::Index> bounds(block_starts.begin(), block_starts.end());
  bounds.push_back(t);
  const auto blocks = bounds.size() - 1;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(round.sum_size), partial(round.sum_size);
  if (round.all_columns) {
    for (std::size_t b = 0; b < blocks; ++b) {
      const Eigen::Index first = bounds[b], count = bounds[b + 1] - first;
      if (count == 0) continue;
      partial.setZero();
      critic.add_partial(observations.middleCols(first, count), time_steps.segment(first, count),
                         targets.segment(first, count), partial);
      sum += partial;
    }
    return sum;
  }
  std::vector<std::vector<Eigen::Index>> members(blocks);
  for (const Eigen::Index c : round.columns) {
    if (c < 0 || c >= t)
      throw std::out_of_range("fit_in_blocks: next_round() listed column " + std::to_string(c) +
                              " of a batch of " + std::to_string(t));
    const auto b =
        static_cast<std::size_t>(std::upper_bound(bounds.begin(), bounds.end() - 1, c) - bounds.begin()) - 1;
    members[b].push_back(c);
  }
  Eigen::MatrixXd gathered_observations;
  Eigen::VectorXd gathered_steps, gathered_targets;
  for (const auto& m : members) {
    if (m.empty()) continue;
    const auto n = static_cast<Eigen::Index>(m.size());
    gathered_observations.resize(observations.rows(), n);
    gathered_steps.resize(n);
    gathered_targets.resize(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Index c = m[static_cast<std::size_t>(k)];
      gathered_observations.col(k) = observations.col(c);
      gathered_steps(k) = time_steps(c);
      gathered_targets(k) = targets(c);
    }
    partial.setZero();
    critic.add_partial(gathered_observations, gathered_steps, gathered_targets, partial);
    sum += partial;
  }
  return sum;
}

// Fits `critic` to the T columns of (observations, time_steps, targets), cut into blocks
// at `block_starts` as round_sum_in_blocks cuts them.
inline void fit_in_blocks(ValueFunction& critic, const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                          const Eigen::Ref<const Eigen::VectorXd>& targets,
                          std::span<const Eigen::Index> block_starts, Rng& rng) {
  FitRound round;
  critic.begin_fit(observations.cols(), rng);
  while (critic.next_round(round))
    critic.finish_round(round_sum_in_blocks(critic, round, observations, time_steps, targets, block_starts));
}

// The whole batch as one block.
inline void fit_in_one_block(ValueFunction& critic, const Eigen::Ref<const Eigen::MatrixXd>& observations,
                             const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                             const Eigen::Ref<const Eigen::VectorXd>& targets, Rng& rng) {
  const Eigen::Index start = 0;
  fit_in_blocks(critic, observations, time_steps, targets, std::span<const Eigen::Index>(&start, 1), rng);
}

}  // namespace pois
