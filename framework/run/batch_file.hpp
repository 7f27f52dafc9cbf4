// batches/iteration-<k>.csv ([run] save_batches): the numbers an iteration decided on, one
// row per episode of its batch, so that an analyst can recompute the estimate, the ESS
// and the bound from them (docs/workflow.md, "Batch files").
//
//   # pois batch: iteration=3 algorithm=p-pois episodes=100 estimate=... bound=... ...
//   episode,return,discounted_return,length,terminated,log_weight,normalized_weight,theta_0,...
//
// The first line holds the iteration's numbers (key=value, the progress.csv names, empty
// where the iteration does not compute one). `episode` is the 0-based index episode draws
// derive from (Rng::derive(seed, iteration - 1, episode, ...)); `return` is undiscounted
// (progress.csv's return columns), `discounted_return` the sum of gamma^t r_t the
// algorithm's estimate averages. log_weight and normalized_weight (exp(log_weight -
// log sum exp(log_weight))) are empty where the iteration has no weights (baselines, the
// last iteration, which is only measured); theta_j are the sampled controller parameters
// of parameter-based algorithms. Reals are written with 17 significant digits.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "pois/batch.hpp"
#include "run/progress_table.hpp"

namespace pois {

// The file's name for 1-based iteration k: iteration-000007.csv (six digits, as the
// checkpoints', so names sort in iteration order).
std::string batch_file_name(std::size_t iteration);

// The whole file for `record` (its report's log_weights) and the batch it was computed on.
std::string format_batch_file(const IterationRecord& record, const Batch& batch, std::string_view algorithm);

}  // namespace pois
