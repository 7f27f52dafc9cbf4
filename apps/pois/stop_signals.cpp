#include "stop_signals.hpp"

#include <csignal>

namespace pois::app {

namespace {

std::atomic<bool> stop_requested{false};
std::atomic<int> stop_signo{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

extern "C" void on_stop_signal(int signo) {
  stop_signo.store(signo);
  stop_requested.store(true);
  std::signal(signo, SIG_DFL);
}

}  // namespace

const std::atomic<bool>& install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return stop_requested;
}

int stop_signal() {
  return stop_signo.load();
}

const std::atomic<int>& stop_signal_number() {
  return stop_signo;
}

}  // namespace pois::app
