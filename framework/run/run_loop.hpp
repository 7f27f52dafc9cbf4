// The run loop: sample, update, log, for run.iterations iterations, into a RunDirectory
// (run/run_directory.hpp): manifest.toml (resolved), progress.csv (a row per iteration,
// written as it goes), events.jsonl, checkpoints/ (every run.checkpoint_every iterations,
// on interruption and at the end; see checkpoint/checkpoint.hpp) and, last,
// summary.json, whose "status" says whether the run is whole; with run.save_batches,
// batches/iteration-<k>.csv (run/batch_file.hpp). A run resumed from a
// checkpoint continues bit-for-bit as if it had never stopped (all but the timing
// columns). A batch whose returns are not finite ends the run as "failed".
#pragma once

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "checkpoint/checkpoint.hpp"
#include "pois/algorithm.hpp"
#include "run/experiment.hpp"
#include "run/progress_table.hpp"
#include "run/run_directory.hpp"

namespace pois {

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
  int stop_signal = 0;               // "interrupted": the signal that asked (on any rank; 0: not known)
};

struct RunControl {
  const std::atomic<bool>* stop = nullptr;  // checked between iterations
  // The signal that set *stop (0: none or not known), agreed on with the other ranks so
  // that rank 0 reports the signal another rank received.
  const std::atomic<int>* stop_signal = nullptr;
  // Continue the run in the directory from this checkpoint (RunDirectory::resume checks
  // and repairs progress.csv; events.jsonl is appended to). Throws InputError when the
  // checkpoint does not belong to this experiment.
  const Checkpoint* resume = nullptr;
  std::filesystem::path resume_path;  // its file (default: checkpoints/iteration-<measured>.ckpt)
  // A distributed run: this is rank 0 of the communicator's ranks (the others run
  // follow_experiment); the stop request and failures are agreed on at the end of every
  // iteration, so all ranks stop after the same one. Null: one process.
  Communicator* communicator = nullptr;
};

// FNV-1a of the resolved manifest without the keys that do not change results
// (iterations, threads, lanes, output, checkpoint_every, save_batches).
std::uint64_t manifest_fingerprint(const ResolvedManifest& manifest);

// Throws InputError unless `checkpoint` continues this experiment in `directory`: written by
// the same manifest (manifest_fingerprint) and algorithm, with as many parameters, and
// fewer measured iterations than run.iterations. run_experiment checks it when resuming;
// the app may check it first, to refuse before it announces anything.
void check_resumable(const Experiment& experiment, const std::filesystem::path& directory,
                     const Checkpoint& checkpoint);

// The update of 1-based `iteration` on the experiment's batch, as the run loop makes it: a
// component's or the algorithm's error is placed "in iteration N (update)"; with ranks, a
// failure on any rank stops every rank. `pois check-plugin` checks algorithms through it.
IterationReport update_iteration(Experiment& experiment, Communicator* communicator, std::size_t iteration);

// Ranks 1..K-1 of a distributed run: the same iterations as rank 0's run_experiment in
// lockstep (sampling their episodes, the same updates), writing nothing. `control.resume`
// is rank 0's checkpoint (the app broadcasts it); `control.stop` this rank's flag. Throws
// RankFailure when a rank failed; returns the status rank 0 records.
RunOutcome follow_experiment(Experiment& experiment, const RunControl& control);

// Runs to completion, or until `stop` becomes true (checked between iterations).
// Exceptions propagate after summary.json records the failure.
RunOutcome run_experiment(Experiment& experiment, RunDirectory& directory, RunObserver* observer,
                          const RunControl& control);
// The same in `directory`, locked for the run (RunLock).
RunOutcome run_experiment(Experiment& experiment, const std::filesystem::path& directory,
                          RunObserver* observer, const std::atomic<bool>* stop = nullptr);
RunOutcome run_experiment(Experiment& experiment, const std::filesystem::path& directory,
                          RunObserver* observer, const RunControl& control);

}  // namespace pois
