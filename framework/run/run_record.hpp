// A run directory read back (the files RunDirectory writes, docs/workflow.md): the status
// summary.json records, the whole rows of progress.csv as progress_table.hpp reads them, and
// whether a process holds the run's lock. For commands that decide about runs they did not
// write (a sweep's or study's seeds); RunDirectory itself is the writer.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "run/progress_table.hpp"

namespace pois {

// summary.json's "status".
enum class RunStatus { running, complete, interrupted, failed };

// The status summary.json records, or nullopt when the file is missing or is not a summary
// pois wrote (no top-level "status" string of the four above).
std::optional<RunStatus> read_run_status(const std::filesystem::path& run);

// Calls `visit` for each whole row of progress.csv, in order, and returns their number:
// rows that end with a line end, parse (parse_progress_row), number themselves 1, 2, ...
// and count episodes and timesteps up. Reading stops at the first row that is not whole
// (a damaged tail `pois resume` repairs); `visit` returning false stops it too. An
// algorithm's own columns after the common ones (progress_table.hpp) are read as numbers
// into IterationRecord::report.columns. A missing file or a header that is not pois's has
// no rows.
std::size_t read_progress_rows(const std::filesystem::path& run,
                               const std::function<bool(const IterationRecord&)>& visit = {});

// Who holds the run's lock (pois.lock, run/run_lock.hpp), seen from outside.
struct LockHolder {
  bool held = false;    // a live process holds the lock now
  long pid = 0;         // the pid the file names: the holder, or one that died holding it
  std::string command;  // its command ("run", "resume", "study", ...)
};
// `probe` true tests the lock itself (a shared flock taken and dropped at once, without
// waiting): for the process that is about to start a run there. false only reads the file:
// a pid it names counts as held (a holder that died leaves its pid too), for readers that
// must not take the lock even for an instant (`pois study --status`).
LockHolder lock_holder(const std::filesystem::path& run, bool probe);

}  // namespace pois
