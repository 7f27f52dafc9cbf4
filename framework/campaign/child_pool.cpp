#include "campaign/child_pool.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace pois::campaign {

namespace fs = std::filesystem;

namespace {

// fork + exec rather than posix_spawn: the child must ask for SIGTERM at its parent's death
// before it runs anything. Between fork and exec only async-signal-safe calls.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t parent = ::getpid();
  int report[2];  // exec failure's errno, back to the parent (closed on a successful exec)
  if (::pipe2(report, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(report[0]), ::close(report[1]);
    throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(error));
  }
  if (pid == 0) {
    int error = 0;
    if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != parent)
      ::_exit(127);  // parent already gone
    // A process group of its own: a signal to the parent's group (Ctrl-C at the terminal,
    // mpirun ending a job) reaches the child once, through the parent, not twice (a second
    // SIGINT or SIGTERM ends a run at once, without its checkpoint).
    ::setpgid(0, 0);
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0 || ::dup2(fd, 1) < 0 || ::dup2(fd, 2) < 0) {
      error = errno;
    } else {
      ::execve(argv[0], argv.data(), environ);
      error = errno;
    }
    [[maybe_unused]] const ssize_t ignored = ::write(report[1], &error, sizeof error);
    ::_exit(127);
  }
  ::close(report[1]);
  int error = 0;
  ssize_t n;
  do n = ::read(report[0], &error, sizeof error);
  while (n < 0 && errno == EINTR);
  ::close(report[0]);
  if (n == static_cast<ssize_t>(sizeof error)) {
    ::waitpid(pid, nullptr, 0);
    throw std::runtime_error("cannot start " + args[0] + " (log " + log_path + "): " + std::strerror(error));
  }
  return pid;
}

}  // namespace

EndKind end_kind(int status) {
  if (!WIFEXITED(status)) return EndKind::killed;
  const int code = WEXITSTATUS(status);
  if (code == 0) return EndKind::complete;
  if (code == 2) return EndKind::refused;
  if (code > 128) return EndKind::interrupted;
  return EndKind::failed;
}

std::string end_text(const RunEnd& e) {
  switch (e.kind) {
    case EndKind::complete:
      return "complete";
    case EndKind::interrupted:
      return "interrupted (checkpoint kept)";
    case EndKind::killed: {
      const int signal = e.code - 128;
      const char* name = signal > 0 ? ::strsignal(signal) : nullptr;
      return "failed (killed by signal " + std::to_string(signal) + (name ? std::string(": ") + name : "") +
             ")";
    }
    default:
      return "failed with exit code " + std::to_string(e.code);
  }
}

int end_code(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

ChildPool::~ChildPool() {
  for (const auto& [pid, r] : running_) ::kill(pid, SIGTERM);
  for (const auto& [pid, r] : running_) ::waitpid(pid, nullptr, 0);
}

void ChildPool::start(std::uint64_t job, const ChildRun& run, const fs::path& log) {
  const pid_t pid = spawn(run.args, log);
  running_[pid] = {job, run.resume, std::chrono::steady_clock::now()};
}

std::optional<RunEnd> ChildPool::wait(const std::atomic<bool>& stop, std::chrono::milliseconds timeout) {
  if (running_.empty()) throw std::logic_error("ChildPool::wait with no child running");
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (stop.load() && !forwarded_) {
      // Each child has its own process group: this is the one signal it gets.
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
      if (pid > 0) continue;
      if (std::chrono::steady_clock::now() >= until) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    RunEnd end;
    end.job = found->second.job;
    end.resumed = found->second.resumed;
    end.kind = end_kind(status);
    end.code = end_code(status);
    end.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - found->second.started).count();
    end.usage = usage;
    running_.erase(found);
    return end;
  }
}

}  // namespace pois::campaign
