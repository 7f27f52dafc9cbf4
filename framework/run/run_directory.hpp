// A run directory and the files a run keeps in it (docs/workflow.md):
//   pois.lock       the RunLock: one writing process at a time
//   manifest.toml   the resolved manifest
//   progress.csv    a row per iteration (run/progress_table.hpp)
//   events.jsonl    what is not a number per iteration
//   checkpoints/    checkpoint/checkpoint.hpp
//   batches/        iteration-<k>.csv with [run] save_batches (run/batch_file.hpp)
//   summary.json    the run's status, written at the start and the end
//   pois.reserve    disk space held while the run writes, given back so that summary.json
//                   can still be written when the disk fills up
// Whole files are replaced atomically (checkpoint/atomic_file.hpp: temporary file, fsync,
// rename); progress.csv and events.jsonl are appended to a line at a time. None is written
// through a symbolic link or read unless it is a regular file (core/regular_file.hpp): a
// link, FIFO or device in the place of one is refused with InputError naming it.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "checkpoint/checkpoint.hpp"
#include "pois/batch.hpp"
#include "run/progress_table.hpp"
#include "run/run_lock.hpp"

namespace pois {

// A line of events.jsonl: {"iteration": i, "wall_s": t, "kind": k, "message": m}.
// Kinds: "algorithm" (IterationReport::events: optimizer warnings, fallbacks),
// "rollback", "non-finite", "checkpoint", "interrupted", "resumed", "repaired", "lock",
// "complete", "failed".
struct RunEvent {
  std::size_t iteration = 0;  // the iteration it belongs to (0: before the first)
  double wall_s = 0;
  std::string kind;
  std::string message;
};

struct RunSummary {
  std::string status;  // "running", "complete", "interrupted", "failed"
  std::string experiment;
  std::size_t iterations = 0, episodes = 0, timesteps = 0;
  double wall_s = 0;
  double last_return_mean = 0;
  std::string error;
  Eigen::VectorXd parameters;
};

// Where a resumed run continues: a checkpoint whose rows progress.csv holds whole.
struct ResumePoint {
  Checkpoint checkpoint;
  std::filesystem::path path;        // its file
  std::size_t recomputed_rows = 0;   // whole rows after it, dropped to be computed again
  std::vector<std::string> repairs;  // damage found and cut off (events "repaired")
};

class RunDirectory {
 public:
  // Takes over a lock on the directory (RunLock::acquire). Throws InputError, before
  // anything changes, when one of the files above (or a checkpoint) is a symbolic link or
  // not a regular file, or checkpoints/ or batches/ is a link or not a directory.
  explicit RunDirectory(RunLock lock);
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  const std::filesystem::path& path() const { return lock_.directory(); }
  const RunLock& lock() const { return lock_; }

  // The algorithm's own progress.csv columns (AlgorithmSpec::columns), before start() or
  // resume(): the header and rows carry them after the common ones.
  void set_extra_columns(ExtraColumns extra) { extra_ = std::move(extra); }

  void write_manifest(const std::string& toml);
  // A new run: no checkpoints, progress.csv holding its header alone, an empty events.jsonl.
  void start();
  // A run continued after `latest` (the directory's latest checkpoint, already checked
  // against the experiment). Every progress.csv row that is kept is parsed and checked:
  // its line end and cells, its iteration number, counters that count up, and the
  // episodes and timesteps each of the run's checkpoints records for its row. When rows
  // the latest checkpoint needs are damaged, the run falls back to the latest earlier
  // checkpoint (same fingerprint) whose rows are whole, and the later checkpoints are
  // removed. progress.csv is cut back to the chosen checkpoint's rows and events.jsonl to
  // its last whole line. Throws InputError naming progress.csv when no checkpoint has
  // whole rows, or when its header is not pois's.
  ResumePoint resume(const Checkpoint& latest, const std::filesystem::path& latest_path);

  void append_row(const IterationRecord& record);
  // batches/iteration-<k>.csv (run/batch_file.hpp), replaced atomically.
  void write_batch(const IterationRecord& record, const Batch& batch, std::string_view algorithm);
  void append_event(const RunEvent& event);
  // Returns the checkpoint's path (checkpoints/iteration-<measured>.ckpt).
  std::filesystem::path save_checkpoint(const Checkpoint& checkpoint);
  void write_summary(const RunSummary& summary);

  // Holds `bytes` of disk in pois.reserve (best effort: nothing when the disk has no room).
  void reserve_space(std::size_t bytes);
  // Gives the reserved space back (before the last writes of a failing run).
  void release_space();

 private:
  class AppendFile;
  void open_appending(bool truncate);
  // Removes the batch files of iterations after `kept` (all with 0): a new run's, or a
  // resumed run's that it computes again (or, with save_batches off, no longer writes).
  void remove_batches_after(std::size_t kept);

  RunLock lock_;
  ExtraColumns extra_;
  std::unique_ptr<AppendFile> progress_, events_;
  bool reserved_ = false;
};

}  // namespace pois
