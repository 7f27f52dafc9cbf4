// SIGINT and SIGTERM ask a run to stop at the end of its iteration. The handler only
// stores into lock-free atomics (async-signal-safe) and restores the default action, so
// a second Ctrl-C ends the process at once (checkpoints are written atomically).
#pragma once

#include <atomic>

namespace pois::app {

const std::atomic<bool>& install_stop_signals();
// The signal that set the flag (0: none).
int stop_signal();
// The same, as the run loop reads it (RunControl::stop_signal).
const std::atomic<int>& stop_signal_number();

}  // namespace pois::app
