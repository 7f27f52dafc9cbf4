// `pois sweep` and `pois study` with their executor chosen by the caller: local child
// processes (`pois sweep|study`) or MPI ranks (`pois-mpi sweep|study`). Everything else,
// from the flags to aggregate.csv, final.csv, the statistics and the figures, is the same
// code.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>

#include "campaign/executor.hpp"
#include "commands.hpp"

namespace pois::app {

struct CampaignExecution {
  std::unique_ptr<campaign::Executor> executor;
  std::size_t threads = 1;           // run.threads of runs whose overrides do not set it (0: the manifest's)
  std::filesystem::path executable;  // the pois the runs use (empty: this executable)
  bool longest_first = false;        // hand out the runs by expected cost, longest first (else seed-major)
  std::string command = "pois";      // for messages: "pois" or "pois-mpi"
  // The progress line rewritten in place on a terminal. Off under mpirun, whose ranks
  // write to a pseudo-terminal even when mpirun's own output goes to a file.
  bool live_line = true;
};

// `execution(runs, jobs)` makes the executor once the plan is known (runs: its size, at
// most SIZE_MAX; jobs: --jobs, 0 for one per core).
using MakeExecution = std::function<CampaignExecution(std::size_t runs, std::size_t jobs)>;

int run_study(const StudyOptions& options, const MakeExecution& execution);
int run_sweep(const SweepOptions& options, const MakeExecution& execution);

// The local executor: min(runs, jobs or cores) child processes, cores / that threads each.
CampaignExecution local_execution(std::size_t runs, std::size_t jobs);

}  // namespace pois::app
