// What a campaign finds in one of its run directories, typed, and what it does about it.
// Read through run/run_record.hpp (summary.json's status, progress.csv's whole rows, the
// run lock), never by searching the files' text.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "run/run_record.hpp"

namespace pois::campaign {

enum class RunState {
  absent,       // nothing there yet (or no checkpoint to continue from): start it
  complete,     // it has the budget's rows, whatever its status (a longer run holds a shorter one's rows)
  stopped,      // stopped cleanly before the budget (a signal, or an earlier, smaller budget): resume it
  interrupted,  // its process died without writing its summary (the lock names a pid no process holds)
  failed,       // summary.json says failed
  running,      // a live process holds its lock
};

const char* name(RunState state);

struct RunInspection {
  RunState state = RunState::absent;
  std::size_t rows = 0;       // whole rows of progress.csv
  bool checkpoint = false;    // a checkpoint to resume from
  LockHolder holder;          // the lock's holder (running), or the process that died holding it
  bool has_manifest = false;  // manifest.toml is there: the run was started
};

// `probe_lock` as lock_holder's: true for the process about to run it, false for readers
// that must not touch the directory.
RunInspection inspect_run(const std::filesystem::path& dir, std::size_t budget, bool probe_lock = true);

// What to do with a run in `state`: keep it, resume it from its checkpoint, start it
// afresh, or leave it (another process runs it).
enum class Decision { keep, resume, start, busy };
Decision decide(const RunInspection& run);

}  // namespace pois::campaign
