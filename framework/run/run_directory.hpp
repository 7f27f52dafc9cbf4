// A run directory and the files a run keeps in it (docs/workflow.md):
//   manifest.toml   the resolved manifest
//   progress.csv    a row per iteration (run/progress_table.hpp)
//   events.jsonl    what is not a number per iteration
//   checkpoints/    checkpoint/checkpoint.hpp
//   summary.json    the run's status, written at the start and the end
// Whole files are replaced atomically (checkpoint/atomic_file.hpp: temporary file, fsync,
// rename); progress.csv and events.jsonl are appended to a line at a time.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "checkpoint/checkpoint.hpp"
#include "run/progress_table.hpp"

namespace pois {

// A line of events.jsonl: {"iteration": i, "wall_s": t, "kind": k, "message": m}.
// Kinds: "algorithm" (IterationReport::events: optimizer warnings, fallbacks),
// "rollback", "checkpoint", "interrupted", "resumed", "complete", "failed".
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
  // Creates the directory if needed.
  explicit RunDirectory(std::filesystem::path path);
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }

  void write_manifest(const std::string& toml);
  // A new run: no checkpoints, progress.csv holding its header alone, an empty events.jsonl.
  void start();
  // A run continued after `checkpoint`: progress.csv is cut back to its rows (throws
  // InputError when it has fewer), events.jsonl is appended to.
  void resume(const Checkpoint& checkpoint);

  void append_row(const IterationRecord& record);
  void append_event(const RunEvent& event);
  // Returns the checkpoint's path (checkpoints/iteration-<measured>.ckpt).
  std::filesystem::path save_checkpoint(const Checkpoint& checkpoint);
  void write_summary(const RunSummary& summary);

 private:
  class AppendFile;
  void open_appending(bool truncate);

  std::filesystem::path path_;
  std::unique_ptr<AppendFile> progress_, events_;
};

}  // namespace pois
