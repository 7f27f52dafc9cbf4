#include "campaign/run_state.hpp"

#include "checkpoint/checkpoint.hpp"

namespace pois::campaign {

namespace fs = std::filesystem;

const char* name(RunState state) {
  switch (state) {
    case RunState::absent:
      return "absent";
    case RunState::complete:
      return "complete";
    case RunState::stopped:
      return "stopped";
    case RunState::interrupted:
      return "interrupted";
    case RunState::failed:
      return "failed";
    case RunState::running:
      return "running";
  }
  return "?";
}

RunInspection inspect_run(const fs::path& dir, std::size_t budget, bool probe_lock) {
  RunInspection r;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return r;
  r.has_manifest = fs::is_regular_file(dir / "manifest.toml", ec);
  r.holder = lock_holder(dir, probe_lock);
  r.rows = read_progress_rows(dir);
  // As `pois resume` needs it: resume itself repairs or refuses a damaged progress.csv.
  r.checkpoint = fs::exists(dir / "progress.csv", ec) && !latest_checkpoint(dir).empty();
  const auto status = read_run_status(dir);
  if (r.holder.held)
    r.state = RunState::running;
  else if (r.rows >= budget && budget > 0)
    r.state = RunState::complete;
  else if (status == RunStatus::failed)
    r.state = RunState::failed;
  else if (status == RunStatus::running || (r.holder.pid != 0 && status != RunStatus::complete))
    r.state = RunState::interrupted;  // died holding the lock: summary.json still says running
  else if (r.checkpoint)
    r.state = RunState::stopped;
  return r;
}

Decision decide(const RunInspection& run) {
  switch (run.state) {
    case RunState::running:
      return Decision::busy;
    case RunState::complete:
      return Decision::keep;
    default:
      return run.checkpoint ? Decision::resume : Decision::start;
  }
}

}  // namespace pois::campaign
