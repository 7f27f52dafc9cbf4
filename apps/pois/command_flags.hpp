// The subcommands pois and pois-mpi share (run, resume, sweep), declared once so that both
// apps read a command line alike and document it alike.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "commands.hpp"

namespace pois::app {

CLI::App* add_run_command(CLI::App& app, RunOptions& options);
CLI::App* add_resume_command(CLI::App& app, ResumeOptions& options, const std::string& description);
// MANIFEST, --seeds, --out and --set; pois adds --jobs (pois-mpi spreads the seeds over ranks).
CLI::App* add_sweep_command(CLI::App& app, SweepOptions& options, const std::string& description);
// FILE, --out, --seeds, --iterations, --figure, --set, --no-png and --status; pois adds --jobs.
CLI::App* add_study_command(CLI::App& app, StudyOptions& options, const std::string& description);

}  // namespace pois::app
