// The run loop: sample, update, log, for run.iterations iterations. Writes the run
// directory: manifest.toml (resolved), progress.csv (a row per iteration, flushed as it
// goes) and, last, summary.json, whose "status" says whether the run is whole.
#pragma once

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "algorithms/algorithm.hpp"
#include "run/experiment.hpp"

namespace pois {

struct IterationRecord {
  std::size_t iteration = 0;   // 1-based: the i-th batch
  std::size_t iterations = 0;  // of the run
  std::size_t episodes = 0;    // cumulative
  std::size_t timesteps = 0;   // cumulative
  double return_mean = 0, return_std = 0, return_min = 0, return_max = 0;  // undiscounted, this batch
  double wall_s = 0;      // cumulative since the start of the run
  double sample_s = 0;    // this iteration's sampling
  double optimize_s = 0;  // this iteration's offline phase
  IterationReport report;
};

// progress.csv's header, in column order.
const std::vector<std::string>& progress_columns();

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_start(const Experiment&) {}
  virtual void on_iteration(const IterationRecord&) {}
};

struct RunOutcome {
  std::string status;  // "complete", "interrupted", "failed"
  std::size_t iterations = 0;
  std::size_t episodes = 0, timesteps = 0;
  double wall_s = 0;
  double last_return_mean = 0;
  std::string error;
};

// Runs to completion, or until `stop` becomes true (checked between iterations).
// Exceptions propagate after summary.json records the failure.
RunOutcome run_experiment(Experiment& experiment, const std::filesystem::path& directory, RunObserver* observer,
                          const std::atomic<bool>* stop = nullptr);

}  // namespace pois
