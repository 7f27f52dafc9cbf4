// pois-mpi: `mpirun -n K pois-mpi run|resume|sweep ...`, the batch's episodes (or a
// sweep's seeds) split over K ranks, with results bit-identical to `pois`'s.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "core/version.hpp"
#include "distributed/metered_communicator.hpp"
#include "integer_flags.hpp"
#include "mpi_commands.hpp"
#include "mpi_communicator.hpp"

int main(int argc, char** argv) {
  using namespace pois::app;
  pois::MpiSession session(argc, argv);
  pois::MpiCommunicator mpi;
  pois::MeteredCommunicator communicator(mpi);
  CLI::App app{
      "pois-mpi: pois run, resume and sweep over the ranks of an MPI job.\n"
      "Start with: mpirun -n K pois-mpi run MANIFEST",
      "pois-mpi"};
  app.set_version_flag("--version", pois::version_text());
  app.require_subcommand(1);

  RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "Run an experiment (the default experiment without MANIFEST)");
  run_cmd->add_option("manifest", run.manifest, "Manifest file (.toml)");
  run_cmd->add_option("--out,-o", run.out,
                      "Run directory (default: run.output, else runs/<name>-<date-time>)");
  run_cmd->add_option("--set", run.overrides, "Override a manifest value: key.path=value (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  run_cmd->add_flag("--force", run.force, "Write into a run directory that already holds a run");
  run_cmd->add_flag("--quiet,-q", run.quiet, "No progress display");

  ResumeOptions resume;
  auto* resume_cmd =
      app.add_subcommand("resume", "Continue a run from its last checkpoint (any number of ranks)");
  resume_cmd->add_option("directory", resume.directory, "Run directory")->required();
  resume_cmd
      ->add_option("--set", resume.overrides,
                   "Change run.iterations (or run.threads, run.lanes, run.checkpoint_every): key=value")
      ->take_all()
      ->allow_extra_args(false);
  resume_cmd->add_flag("--quiet,-q", resume.quiet, "No progress display");

  SweepOptions sweep;
  auto* sweep_cmd =
      app.add_subcommand("sweep", "Run a manifest over several seeds, the seeds spread over the ranks");
  sweep_cmd->add_option("manifest", sweep.manifest, "Manifest file (.toml)")->required();
  sweep_cmd->add_option("--seeds,-k", sweep.seeds, "Number of seeds: run.seed, run.seed + 1, ...")
      ->required()
      ->check(integer_flag<std::int64_t>());
  sweep_cmd->add_option("--out,-o", sweep.out, "Sweep directory (seed-<s>/ per seed, aggregate.csv)")
      ->required();
  sweep_cmd->add_option("--set", sweep.overrides, "Override a manifest value for every seed: key.path=value")
      ->take_all()
      ->allow_extra_args(false);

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
  return exit_bad_input;
}
