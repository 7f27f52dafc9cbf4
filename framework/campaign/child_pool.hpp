// The campaign's local executor: `pois run` / `pois resume` child processes, one per run
// directory, at most `parallel` at once, each writing its own log (appended to: a refused
// or resumed child never truncates what an earlier one wrote). Each child has a process
// group of its own; a stop request (SIGINT, SIGTERM) reaches it once, forwarded as
// SIGTERM, and it checkpoints and ends. Each child also gets SIGTERM when this process
// dies (PR_SET_PDEATHSIG), so a killed parent leaves no child running on.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <map>

#include "campaign/executor.hpp"

namespace pois::campaign {

class ChildPool : public Executor {
 public:
  explicit ChildPool(std::size_t parallel) : parallel_(parallel) {}
  // Children still running (the caller's loop was left by an exception) get SIGTERM and
  // are waited for, so none outlives the command.
  ~ChildPool() override;
  ChildPool(const ChildPool&) = delete;
  ChildPool& operator=(const ChildPool&) = delete;

  std::size_t slots() const override { return parallel_; }
  std::size_t running() const override { return running_.size(); }
  // Starts `run` with stdout and stderr appended to `log`. Throws std::runtime_error when
  // it cannot.
  void start(std::uint64_t job, const ChildRun& run, const std::filesystem::path& log) override;
  std::optional<RunEnd> wait(const std::atomic<bool>& stop, std::chrono::milliseconds timeout) override;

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

}  // namespace pois::campaign
