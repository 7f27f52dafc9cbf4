// Where a campaign's runs execute: an executor starts ordinary one-process runs (`pois run`
// or `pois resume` command lines) and reports how each ended. ChildPool (child_pool.hpp)
// runs them as child processes of this one; pois-mpi's executor hands them to MPI ranks.
// The campaign loop (campaign.hpp) decides what to start; an executor only runs it.
#pragma once

#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pois::campaign {

// What to start for one run directory.
struct ChildRun {
  std::vector<std::string> args;  // args[0]: the pois executable
  bool resume = false;            // continues a checkpointed run
};

// How a run's process ended, typed (exit codes of docs/workflow.md).
enum class EndKind {
  complete,     // exit 0
  interrupted,  // exit 128 + signal: stopped by a signal it caught, checkpoint kept
  failed,       // exit 1: a failure while running
  refused,      // exit 2: bad input (a directory in use, a checkpoint of another experiment, ...)
  killed,       // ended by a signal it did not catch (SIGKILL, the OOM killer): no checkpoint of its last
                // iterations
};

struct RunEnd {
  std::uint64_t job = 0;  // the caller's number for it
  bool resumed = false;   // it was started as `pois resume` (ChildRun::resume)
  EndKind kind = EndKind::failed;
  int code = 0;  // the exit code, or 128 + the signal that ended it
  double wall_s = 0;
  rusage usage{};  // its CPU times
};

// How a run that did not complete ended, as printed after its name: "failed with exit code
// 2", "failed (killed by signal 9: Killed)" (EndKind::killed), "interrupted (checkpoint
// kept)".
std::string end_text(const RunEnd& end);

// Types an exit status (waitpid's).
EndKind end_kind(int wait_status);
// The exit code or 128 + signal of a wait status.
int end_code(int wait_status);

class Executor {
 public:
  virtual ~Executor() = default;
  // Runs at once, and those running now.
  virtual std::size_t slots() const = 0;
  virtual std::size_t running() const = 0;
  bool has_room() const { return running() < slots(); }
  bool empty() const { return running() == 0; }
  // Starts `run` with its console output appended to `log`. Throws std::runtime_error when
  // it cannot.
  virtual void start(std::uint64_t job, const ChildRun& run, const std::filesystem::path& log) = 0;
  // Waits up to `timeout` for a run to end (there must be one running); nullopt when none
  // did. Once `stop` is true, every running run is asked to stop (SIGTERM), once.
  virtual std::optional<RunEnd> wait(const std::atomic<bool>& stop, std::chrono::milliseconds timeout) = 0;
};

}  // namespace pois::campaign
