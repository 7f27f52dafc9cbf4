// The commands of `pois-mpi` (run, resume, sweep, study under mpirun). Every rank calls the
// same command; rank 0 reads the inputs, owns the run directory and prints, the others
// follow. Exit codes as `pois`'s (commands.hpp) on every rank.
#pragma once

#include "commands.hpp"
#include "distributed/communicator.hpp"

namespace pois::app {

int mpi_run_command(Communicator& communicator, const RunOptions& options);
int mpi_resume_command(Communicator& communicator, const ResumeOptions& options);
int mpi_sweep_command(Communicator& communicator, const SweepOptions& options);
int mpi_study_command(Communicator& communicator, const StudyOptions& options);

}  // namespace pois::app
