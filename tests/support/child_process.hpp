// Runs a piece of a test in a forked child, so that a crash or a hang fails the test
// instead of killing the test binary.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <exception>
#include <functional>
#include <string>

namespace pois::testing {

struct ChildOutcome {
  int signal = 0;      // the signal that ended the child (SIGALRM: it ran out of time), or 0
  std::string output;  // what `work` returned, or "threw: <what>"
};

// `work` runs in a child (the caller must be single-threaded); the child is killed by
// SIGALRM after `seconds`.
inline ChildOutcome run_in_child(const std::function<std::string()>& work, unsigned seconds = 20) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return {-1, "pipe failed"};
  const pid_t pid = ::fork();
  if (pid < 0) return {-1, "fork failed"};
  if (pid == 0) {
    ::close(pipe_fds[0]);
    ::alarm(seconds);
    std::string out;
    try {
      out = work();
    } catch (const std::exception& e) {
      out = std::string("threw: ") + e.what();
    } catch (...) {
      out = "threw: unknown exception";
    }
    for (std::size_t done = 0; done < out.size();) {
      const ssize_t n = ::write(pipe_fds[1], out.data() + done, out.size() - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  ChildOutcome outcome;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0) break;
    outcome.output.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
  return outcome;
}

}  // namespace pois::testing
