#include "command_flags.hpp"

#include <cstdint>

#include "integer_flags.hpp"

namespace pois::app {

CLI::App* add_run_command(CLI::App& app, RunOptions& options) {
  CLI::App* c = app.add_subcommand("run", "Run an experiment (the default experiment without MANIFEST)");
  c->add_option("manifest", options.manifest, "Manifest file (.toml)");
  c->add_option("--out,-o", options.out, "Run directory (default: run.output, else runs/<name>-<date-time>)");
  c->add_option("--set", options.overrides, "Override a manifest value: key.path=value (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  c->add_flag("--force", options.force, "Write into a run directory that already holds a run");
  c->add_flag("--quiet,-q", options.quiet, "No progress display");
  return c;
}

CLI::App* add_resume_command(CLI::App& app, ResumeOptions& options, const std::string& description) {
  CLI::App* c = app.add_subcommand("resume", description);
  c->add_option("directory", options.directory, "Run directory")->required();
  // The keys check_resume_overrides accepts.
  c->add_option("--set", options.overrides,
                "Change run.iterations (or run.threads, run.lanes, run.checkpoint_every, run.save_batches): "
                "key=value")
      ->take_all()
      ->allow_extra_args(false);
  c->add_flag("--quiet,-q", options.quiet, "No progress display");
  return c;
}

CLI::App* add_sweep_command(CLI::App& app, SweepOptions& options, const std::string& description) {
  CLI::App* c = app.add_subcommand("sweep", description);
  c->add_option("manifest", options.manifest, "Manifest file (.toml)")->required();
  c->add_option("--seeds,-k", options.seeds, "Number of seeds: run.seed, run.seed + 1, ...")
      ->required()
      ->check(integer_flag<std::int64_t>());
  c->add_option("--out,-o", options.out, "Sweep directory (seed-<s>/ per seed, aggregate.csv)")->required();
  c->add_option("--set", options.overrides, "Override a manifest value for every seed: key.path=value")
      ->take_all()
      ->allow_extra_args(false);
  return c;
}

CLI::App* add_study_command(CLI::App& app, StudyOptions& options, const std::string& description) {
  CLI::App* c = app.add_subcommand("study", description);
  // Not required by CLI11: --status DIR needs neither (study_command says which is missing).
  c->add_option("file", options.file, "Study file (.toml), e.g. apps/studies/paper-linear.toml");
  c->add_option("--out,-o", options.out, "Study directory (FIGURE/CURVE/seed-<s>/, figures, final.csv)");
  c->add_option("--seeds", options.seeds, "Seeds per curve, instead of the study file's")
      ->check(integer_flag<std::int64_t>());
  c->add_option("--iterations", options.iterations,
                "Budget of every curve in iterations, instead of the file's")
      ->check(integer_flag<std::int64_t>());
  c->add_option("--figure", options.figures, "Only this figure (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  c->add_option("--set", options.overrides, "Override a manifest value in every run: key.path=value")
      ->take_all()
      ->allow_extra_args(false);
  c->add_flag_function(
      "--no-png", [&options](std::int64_t) { options.png = false; }, "Do not convert the figures to PNG");
  c->add_option("--status", options.status,
                "Report the progress of the study in DIR (running here or elsewhere) without touching it");
  return c;
}

}  // namespace pois::app
