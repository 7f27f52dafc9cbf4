// pois-mpi: `mpirun -n K pois-mpi run|resume|sweep|study ...`, the batch's episodes (or a
// sweep's or study's runs) split over K ranks, with results bit-identical to `pois`'s.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "command_flags.hpp"
#include "core/version.hpp"
#include "distributed/metered_communicator.hpp"
#include "mpi_commands.hpp"
#include "mpi_communicator.hpp"

int main(int argc, char** argv) {
  using namespace pois::app;
  pois::MpiSession session(argc, argv);
  pois::MpiCommunicator mpi;
  pois::MeteredCommunicator communicator(mpi);
  CLI::App app{
      "pois-mpi: pois run, resume, sweep and study over the ranks of an MPI job.\n"
      "Start with: mpirun -n K pois-mpi run MANIFEST",
      "pois-mpi"};
  app.set_version_flag("--version", pois::version_text());
  app.require_subcommand(1);

  RunOptions run;
  CLI::App* run_cmd = add_run_command(app, run);
  ResumeOptions resume;
  CLI::App* resume_cmd =
      add_resume_command(app, resume, "Continue a run from its last checkpoint (any number of ranks)");
  SweepOptions sweep;
  CLI::App* sweep_cmd =
      add_sweep_command(app, sweep, "Run a manifest over several seeds, the seeds spread over the ranks");
  StudyOptions study;
  CLI::App* study_cmd = add_study_command(
      app, study, "Run a study file, its runs handed out over the ranks (longest expected first)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return communicator.rank() == 0 ? app.exit(e) : 0;
  } catch (const CLI::CallForAllHelp& e) {
    return communicator.rank() == 0 ? app.exit(e) : 0;
  } catch (const CLI::CallForVersion& e) {
    return communicator.rank() == 0 ? app.exit(e) : 0;
  } catch (const CLI::ParseError& e) {
    // Every rank has the same command line: each fails alike, rank 0 says why.
    if (communicator.rank() == 0)
      std::cerr << "pois-mpi: " << e.what() << "\n"
                << "Run 'pois-mpi --help' for usage.\n";
    return exit_bad_input;
  }
  if (*run_cmd) return mpi_run_command(communicator, run);
  if (*resume_cmd) return mpi_resume_command(communicator, resume);
  if (*sweep_cmd) return mpi_sweep_command(communicator, sweep);
  if (*study_cmd) return mpi_study_command(communicator, study);
  return exit_bad_input;
}
