// pois: run, validate and inspect policy-search experiments described by TOML manifests.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "core/version.hpp"

int main(int argc, char** argv) {
  using namespace pois::app;
  CLI::App app{"pois: policy optimization via importance sampling.\n"
               "Runs experiments described by TOML manifests with plugin components.",
               "pois"};
  app.set_version_flag("--version", pois::version_text());
  app.require_subcommand(1);

  RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "Run an experiment (the default experiment without MANIFEST)");
  run_cmd->add_option("manifest", run.manifest, "Manifest file (.toml)");
  run_cmd->add_option("--out,-o", run.out, "Run directory (default: run.output, else runs/<name>-<date-time>)");
  run_cmd->add_option("--set", run.overrides, "Override a manifest value: key.path=value (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  run_cmd->add_flag("--force", run.force, "Write into a run directory that already holds a run");
  run_cmd->add_flag("--quiet,-q", run.quiet, "No progress lines");

  std::string validate_manifest;
  std::vector<std::string> validate_overrides;
  auto* validate_cmd = app.add_subcommand("validate", "Check a manifest and build its components without running");
  validate_cmd->add_option("manifest", validate_manifest, "Manifest file (.toml)")->required();
  validate_cmd->add_option("--set", validate_overrides, "Override a manifest value: key.path=value (repeatable)")
      ->take_all()
      ->allow_extra_args(false);

  bool verbose = false, markdown = false;
  std::vector<std::string> paths;
  auto* plugins_cmd = app.add_subcommand("plugins", "List the plugin libraries and their components");
  plugins_cmd->add_flag("--verbose,-v", verbose, "Load each library and print every component's parameters");
  plugins_cmd->add_flag("--markdown", markdown, "Print the parameter reference as Markdown (docs/components.md)");
  plugins_cmd->add_option("--path", paths, "Also search this directory first (repeatable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "pois: " << e.what() << "\n" << "Run 'pois --help' for usage.\n";
    return exit_bad_input;
  }

  if (*run_cmd) return run_command(run);
  if (*validate_cmd) return validate_command(validate_manifest, validate_overrides);
  if (*plugins_cmd) return markdown ? reference_command(paths) : plugins_command(verbose, paths);
  return exit_bad_input;
}
