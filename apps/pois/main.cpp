// pois: run, validate and inspect policy-search experiments described by TOML manifests.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "command_flags.hpp"
#include "commands.hpp"
#include "core/version.hpp"
#include "integer_flags.hpp"

int main(int argc, char** argv) {
  using namespace pois::app;
  CLI::App app{
      "pois: policy optimization via importance sampling.\n"
      "Runs experiments described by TOML manifests with plugin components.",
      "pois"};
  app.set_version_flag("--version", pois::version_text());
  app.require_subcommand(1);
  const CLI::Validator int64_flag = integer_flag<std::int64_t>(), uint64_flag = integer_flag<std::uint64_t>();

  RunOptions run;
  CLI::App* run_cmd = add_run_command(app, run);
  ResumeOptions resume;
  CLI::App* resume_cmd = add_resume_command(app, resume, "Continue a run from its last checkpoint");

  EvalOptions eval;
  auto* eval_cmd =
      app.add_subcommand("eval", "Evaluate a run's learned policy: mean return with a 95% interval");
  eval_cmd->add_option("source", eval.source, "Run directory (its last checkpoint) or checkpoint file")
      ->required();
  eval_cmd->add_option("--episodes,-n", eval.episodes, "Episodes to roll out (default 100)")
      ->check(int64_flag);
  eval_cmd->add_option("--seed", eval.seed, "Evaluation seed (default: the run's seed)")->check(uint64_flag);
  eval_cmd->add_option("--trace", eval.trace, "Write every step to this CSV file");
  eval_cmd->add_option("--render", eval.render,
                       "Write one episode as an animated SVG (the task's drawing, or its observations), or "
                       "as a still PNG (FILE.png, with rsvg-convert)");
  eval_cmd->add_option("--episode", eval.episode, "The episode --render draws, 0 to episodes - 1 (default 0)")
      ->check(int64_flag);
  eval_cmd
      ->add_option(
          "--frame", eval.frame,
          "--render draws a still of this step (0: after reset; negative from the end, -1: the last)")
      ->check(int64_flag);
  eval_cmd
      ->add_option("--filmstrip", eval.filmstrip,
                   "--render draws this many steps side by side, first to last (2 to 32)")
      ->check(int64_flag);
  eval_cmd->add_flag(
      "--stochastic", eval.stochastic,
      "Sample actions (action-based) or controller parameters (parameter-based) instead of the mean");

  SweepOptions sweep;
  CLI::App* sweep_cmd =
      add_sweep_command(app, sweep, "Run a manifest over several seeds and aggregate the learning curves");
  sweep_cmd->add_option("--jobs,-j", sweep.jobs, "Seeds run at once (default: one per core)")
      ->check(int64_flag);

  StudyOptions study;
  CLI::App* study_cmd = add_study_command(
      app, study,
      "Run a study file (figures x curves x seeds) resumably on all cores, then draw its figures");
  study_cmd->add_option("--jobs,-j", study.jobs, "Runs at once (default: one per core)")->check(int64_flag);

  PlotOptions plot;
  bool no_png = false;
  auto* plot_cmd = app.add_subcommand("plot", "Draw learning curves of runs and sweeps as SVG (and PNG)");
  plot_cmd->add_option("inputs", plot.inputs, "Run or sweep directories, one series each")->required();
  plot_cmd
      ->add_option("-o,--out", plot.out, "Figure file (.svg); for a study directory, a directory of figures")
      ->required();
  plot_cmd->add_option("--x", plot.x, "x axis: trajectories (default), iterations or timesteps");
  plot_cmd->add_option("--y", plot.y,
                       "y axis: return_mean (default, with its band), or any other progress.csv column of "
                       "run directories, an algorithm's own columns included");
  plot_cmd->add_option("--label", plot.labels, "Legend entry per input, in order (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  plot_cmd->add_option("--title", plot.title, "Figure title");
  plot_cmd->add_flag("--no-png", no_png, "Do not convert the figure to PNG");

  std::string validate_manifest;
  std::vector<std::string> validate_overrides;
  auto* validate_cmd =
      app.add_subcommand("validate", "Check a manifest and build its components without running");
  validate_cmd->add_option("manifest", validate_manifest, "Manifest file (.toml)")->required();
  validate_cmd
      ->add_option("--set", validate_overrides, "Override a manifest value: key.path=value (repeatable)")
      ->take_all()
      ->allow_extra_args(false);

  bool verbose = false, markdown = false;
  std::vector<std::string> paths;
  auto* plugins_cmd = app.add_subcommand("plugins", "List the plugin libraries and their components");
  plugins_cmd->add_flag("--verbose,-v", verbose, "Load each library and print every component's parameters");
  plugins_cmd->add_flag("--markdown", markdown,
                        "Print the parameter reference as Markdown (docs/components.md)");
  plugins_cmd->add_option("--path", paths, "Also search this directory first (repeatable)");

  CheckPluginOptions check;
  auto* check_cmd = app.add_subcommand(
      "check-plugin", "Run conformance checks on a plugin library's components and algorithms");
  check_cmd->add_option("library", check.library, "pois-NAME.so file, or NAME on the plugin search path")
      ->required();
  check_cmd->add_option("--component", check.component, "Check only this component or algorithm");
  check_cmd
      ->add_option("--param", check.params,
                   "Parameter (or algorithm setting) of the --component: NAME=VALUE (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  check_cmd->add_option("--steps", check.steps, "Steps per environment episode at most (default 100)")
      ->check(int64_flag);
  check_cmd->add_option("--lanes", check.lanes, "Lanes of the lane-independence check (default 3)")
      ->check(int64_flag);
  check_cmd->add_option("--seed", check.seed, "Seed of every random input (default 1)")->check(uint64_flag);
  check_cmd->add_option("--manifest", check.manifest,
                        "Check algorithms in this experiment (default: a small cartpole-classic one)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "pois: " << e.what() << "\n"
              << "Run 'pois --help' for usage.\n";
    return exit_bad_input;
  }

  if (*run_cmd) return run_command(run);
  if (*resume_cmd) return resume_command(resume);
  if (*eval_cmd) return eval_command(eval);
  if (*sweep_cmd) return sweep_command(sweep);
  if (*study_cmd) {
    return study_command(study);
  }
  if (*plot_cmd) {
    plot.png = !no_png;
    return plot_command(plot);
  }
  if (*validate_cmd) return validate_command(validate_manifest, validate_overrides);
  if (*check_cmd) return check_plugin_command(check);
  if (*plugins_cmd) return markdown ? reference_command(paths) : plugins_command(verbose, paths);
  return exit_bad_input;
}
