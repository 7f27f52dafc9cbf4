// Progress of a run on the console. On a terminal: one status line rewritten in place
// (iteration i/n, mean return, bound, ESS, environment steps per second, elapsed, ETA).
// Otherwise: one plain line per iteration. Events go to events.jsonl; only what resume
// repaired and a lock taken over from a killed process are also printed, since they change
// what the user's directory holds. The app prints the outcome (complete, interrupted,
// failed) itself.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "run/run_loop.hpp"

namespace pois::app {

// Whether progress on `out` may rewrite one line in place: `out` is a terminal, and the
// process was not started by an MPI launcher. Open MPI's mpirun gives its ranks a
// pseudo-terminal whatever its own output goes to, so a rank cannot tell a terminal from a
// redirected log: a launched process (OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK set, as
// Open MPI, PMIx launchers such as srun --mpi=pmix, and MPICH's hydra set them) prints
// plain lines.
bool live_console(std::FILE* out);

class ConsoleProgress final : public RunObserver {
 public:
  // `live`: rewrite one line in place (stdout is a terminal).
  ConsoleProgress(std::FILE* out, bool live) : out_(out), live_(live) {}
  ~ConsoleProgress() override { finish(); }
  void on_start(const Experiment& experiment) override;
  void on_iteration(const IterationRecord& record) override;
  void on_event(const RunEvent& event) override;
  // Ends the live line so later output starts on a fresh one.
  void finish();
  // The MPI ranks of the run (pois-mpi): shown on every progress line when more than one.
  void set_ranks(int ranks) { ranks_ = ranks; }
  // A resumed run: on_start first says where it continues. on_start comes after the run
  // loop has checked the checkpoint against the budget and the directory, so a refused
  // resume never announces itself. `rows`: the progress.csv rows already there.
  void set_resumed(std::string directory, std::size_t rows) {
    resumed_directory_ = std::move(directory);
    resumed_rows_ = rows;
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string ranks_text() const;  // ", K ranks" or empty
  std::FILE* out_;
  bool live_;
  std::vector<ReportColumn> columns_;  // the algorithm's own, shown after ess
  bool line_open_ = false;
  Clock::time_point session_start_{};
  std::size_t session_first_ = 0;  // iterations done before this session (resume)
  bool first_seen_ = false;
  int ranks_ = 1;
  std::string resumed_directory_;  // empty: a new run
  std::size_t resumed_rows_ = 0;
};

}  // namespace pois::app
