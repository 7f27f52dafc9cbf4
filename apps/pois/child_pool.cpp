#include "child_pool.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "checkpoint/checkpoint.hpp"
#include "child_runs.hpp"

extern char** environ;

namespace pois::app {

namespace fs = std::filesystem;

namespace {

pid_t spawn(const std::vector<std::string>& args, const fs::path& log, bool append) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(),
                                   O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

}  // namespace

ChildRun child_run(const fs::path& dir, const std::string& manifest,
                   const std::vector<std::string>& overrides, std::uint64_t seed, std::size_t iterations,
                   std::size_t threads) {
  ChildRun r;
  r.args.push_back(fs::read_symlink("/proc/self/exe").string());
  const std::string budget = "run.iterations=" + std::to_string(iterations);
  std::error_code ec;
  r.resume = fs::exists(dir / "progress.csv", ec) && !latest_checkpoint(dir).empty();
  if (r.resume) {
    r.args.insert(r.args.end(), {"resume", dir.string(), "--quiet", "--set", budget});
  } else {
    r.args.insert(r.args.end(), {"run", manifest, "--out", dir.string(), "--quiet", "--force"});
    for (const auto& s : overrides) r.args.insert(r.args.end(), {"--set", s});
    r.args.insert(r.args.end(), {"--set", "run.seed=" + std::to_string(seed), "--set", budget});
  }
  if (!overrides_set(overrides, "run.threads"))
    r.args.insert(r.args.end(), {"--set", "run.threads=" + std::to_string(threads)});
  return r;
}

std::string ChildEnd::how() const {
  if (signal) return "(killed by signal " + std::to_string(signal) + ": " + strsignal(signal) + ")";
  return "with exit code " + std::to_string(code);
}

ChildPool::~ChildPool() {
  for (const auto& [pid, r] : running_) ::kill(pid, SIGTERM);
  for (const auto& [pid, r] : running_) ::waitpid(pid, nullptr, 0);
}

void ChildPool::start(std::uint64_t job, const ChildRun& run, const fs::path& log) {
  const pid_t pid = spawn(run.args, log, run.resume);
  running_[pid] = {job, run.resume, std::chrono::steady_clock::now()};
}

ChildEnd ChildPool::wait(const std::atomic<bool>& stop) {
  if (running_.empty()) throw std::logic_error("ChildPool::wait with no child running");
  for (;;) {
    if (stop.load() && !forwarded_) {
      // Children in our terminal's process group have the signal already; others need it.
      for (const auto& [pid, r] : running_) ::kill(pid, SIGTERM);
      forwarded_ = true;
    }
    int status = 0;
    rusage usage{};
    const pid_t pid = ::wait4(-1, &status, WNOHANG, &usage);
    if (pid < 0 && errno == ECHILD) {
      // Someone else reaped them: their pids may already be another process's.
      running_.clear();
      throw std::runtime_error("the child processes were lost (waited for by another part of the process)");
    }
    const auto found = pid > 0 ? running_.find(pid) : running_.end();
    if (found == running_.end()) {
      if (pid <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    ChildEnd end;
    end.job = found->second.job;
    end.resumed = found->second.resumed;
    end.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    end.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    end.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - found->second.started).count();
    end.usage = usage;
    running_.erase(found);
    return end;
  }
}

}  // namespace pois::app
