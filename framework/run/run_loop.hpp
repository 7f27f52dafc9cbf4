// The run loop: sample, update, log, for run.iterations iterations. Writes the run
// directory: manifest.toml (resolved), progress.csv (a row per iteration, flushed as it
// goes), events.jsonl (what is not a number per iteration), checkpoints/ (every
// run.checkpoint_every iterations, on interruption and at the end; see
// checkpoint/checkpoint.hpp) and, last, summary.json, whose "status" says whether the
// run is whole. A run resumed from a checkpoint continues bit-for-bit as if it had never
// stopped (all but the timing columns).
#pragma once

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "algorithms/algorithm.hpp"
#include "checkpoint/checkpoint.hpp"
#include "run/experiment.hpp"

namespace pois {

struct IterationRecord {
  std::size_t iteration = 0;   // 1-based: the i-th batch
  std::size_t iterations = 0;  // of the run
  std::size_t episodes = 0;    // cumulative
  std::size_t timesteps = 0;   // cumulative
  std::size_t batch_timesteps = 0;  // this batch
  double return_mean = 0, return_std = 0, return_min = 0, return_max = 0;  // undiscounted, this batch
  double wall_s = 0;      // cumulative since the start of the run
  double sample_s = 0;    // this iteration's sampling
  double optimize_s = 0;  // this iteration's offline phase
  IterationReport report;
};

// progress.csv's header, in column order.
const std::vector<std::string>& progress_columns();

// A line of events.jsonl: {"iteration": i, "wall_s": t, "kind": k, "message": m}.
// Kinds: "algorithm" (IterationReport::events: optimizer warnings, fallbacks),
// "rollback", "checkpoint", "interrupted", "resumed", "complete", "failed".
struct RunEvent {
  std::size_t iteration = 0;  // the iteration it belongs to (0: before the first)
  double wall_s = 0;
  std::string kind;
  std::string message;
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_start(const Experiment&) {}
  virtual void on_iteration(const IterationRecord&) {}
  virtual void on_event(const RunEvent&) {}
};

struct RunOutcome {
  std::string status;  // "complete", "interrupted", "failed"
  std::size_t iterations = 0;
  std::size_t episodes = 0, timesteps = 0;
  double wall_s = 0;
  double last_return_mean = 0;
  std::string error;
  std::filesystem::path checkpoint;  // the last checkpoint written (empty: none)
};

struct RunControl {
  const std::atomic<bool>* stop = nullptr;  // checked between iterations
  // Continue the run in the directory from this checkpoint: progress.csv is cut back to
  // its rows, events.jsonl is appended to. Throws InputError when the checkpoint does not
  // belong to this experiment.
  const Checkpoint* resume = nullptr;
};

// FNV-1a of the resolved manifest without the keys that do not change results
// (iterations, threads, lanes, output, checkpoint_every).
std::uint64_t manifest_fingerprint(const ResolvedManifest& manifest);

// Runs to completion, or until `stop` becomes true (checked between iterations).
// Exceptions propagate after summary.json records the failure.
RunOutcome run_experiment(Experiment& experiment, const std::filesystem::path& directory, RunObserver* observer,
                          const std::atomic<bool>* stop = nullptr);
RunOutcome run_experiment(Experiment& experiment, const std::filesystem::path& directory, RunObserver* observer,
                          const RunControl& control);

}  // namespace pois
