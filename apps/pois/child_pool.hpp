// The `pois run` / `pois resume` child processes of `pois sweep` and `pois study`: one per
// run directory, at most `parallel` at once, each writing its own log. A stop request
// (SIGINT, SIGTERM) reaches every child once, as SIGTERM, also those outside the
// terminal's process group; each then checkpoints and ends.
#pragma once

#include <sys/resource.h>
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pois::app {

// What to start for one run directory.
struct ChildRun {
  std::vector<std::string> args;  // args[0]: this executable
  bool resume = false;            // continues a checkpointed run (its log is appended to)
};

// `pois resume DIR` when DIR holds a run with a checkpoint, else `pois run MANIFEST --out
// DIR --force` with `overrides` and run.seed; both to `iterations`, quiet, and with
// run.threads = `threads` unless an override sets it.
ChildRun child_run(const std::filesystem::path& dir, const std::string& manifest,
                   const std::vector<std::string>& overrides, std::uint64_t seed, std::size_t iterations,
                   std::size_t threads);

// How a child ended: 0 complete, an exit code above 128 interrupted (pois saved its
// checkpoint and exited 128 + signal), else failed, as is a child a signal killed (SIGKILL
// from the OOM killer: code 128 + signal too, but `signal` set).
struct ChildEnd {
  std::uint64_t job = 0;  // the caller's number for it
  bool resumed = false;   // it was started as `pois resume` (ChildRun::resume)
  int code = 0;
  int signal = 0;  // the signal that killed it, 0 when it exited
  bool interrupted() const { return signal == 0 && code > 128; }
  // How it failed, after "failed ": "with exit code 2", "(killed by signal 9: Killed)".
  std::string how() const;
  double wall_s = 0;
  rusage usage{};  // its CPU times
};

class ChildPool {
 public:
  explicit ChildPool(std::size_t parallel) : parallel_(parallel) {}
  // Children still running (the caller's loop was left by an exception) get SIGTERM and
  // are waited for, so none outlives the command.
  ~ChildPool();
  ChildPool(const ChildPool&) = delete;
  ChildPool& operator=(const ChildPool&) = delete;

  bool has_room() const { return running_.size() < parallel_; }
  bool empty() const { return running_.empty(); }
  // Starts `run` with stdout and stderr into `log`. Throws std::runtime_error when it cannot.
  void start(std::uint64_t job, const ChildRun& run, const std::filesystem::path& log);
  // Waits for a child to end (the pool must not be empty). Once `stop` is true, every
  // running child is sent SIGTERM, once.
  ChildEnd wait(const std::atomic<bool>& stop);

 private:
  struct Running {
    std::uint64_t job;
    bool resumed;
    std::chrono::steady_clock::time_point started;
  };
  std::size_t parallel_;
  std::map<pid_t, Running> running_;
  bool forwarded_ = false;
};

}  // namespace pois::app
