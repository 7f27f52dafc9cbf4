#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "console_progress.hpp"
#include "core/errors.hpp"
#include "default_manifest.hpp"
#include "manifest/document.hpp"
#include "manifest/resolve.hpp"
#include "run/experiment.hpp"
#include "run/run_loop.hpp"

namespace pois::app {

namespace fs = std::filesystem;

namespace {

struct Loaded {
  std::unique_ptr<Registry> registry;  // outlives everything made from its libraries
  ResolvedManifest manifest;
  std::unique_ptr<Experiment> experiment;
  std::string name;  // manifest stem
};

std::unique_ptr<Loaded> load(const std::string& manifest, const std::vector<std::string>& overrides) {
  auto l = std::make_unique<Loaded>();
  ManifestDocument doc = manifest.empty()
                             ? ManifestDocument::parse_string(default_manifest_text,
                                                              std::string("<default experiment: ") +
                                                                  default_manifest_name + ".toml>",
                                                              fs::current_path())
                             : ManifestDocument::parse_file(manifest);
  l->name = manifest.empty() ? default_manifest_name : fs::path(manifest).stem().string();
  for (const auto& o : overrides) doc.apply_override(o);
  l->manifest = resolve_manifest(doc, l->registry);
  l->experiment = std::make_unique<Experiment>(l->manifest);
  return l;
}

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

fs::path default_directory(const std::string& name) {
  fs::path base = fs::path("runs") / (name + "-" + timestamp());
  fs::path p = base;
  for (int i = 2; fs::exists(p); ++i) p = base.string() + "-" + std::to_string(i);
  return p;
}

}  // namespace

int run_command(const RunOptions& options) {
  std::unique_ptr<Loaded> loaded;
  fs::path directory;
  try {
    loaded = load(options.manifest, options.overrides);
    if (!options.out.empty())
      directory = options.out;
    else if (!loaded->manifest.run.output.empty())
      directory = loaded->manifest.run.output;
    else
      directory = default_directory(loaded->name);
    std::error_code ec;
    if (fs::exists(directory / "progress.csv", ec) && !options.force)
      throw InputError({options.out.empty() ? "run.output" : "--out", 0, 0},
                       directory.string() + " already holds a run; choose another directory or pass --force");
    if (fs::exists(directory, ec) && !fs::is_directory(directory, ec))
      throw InputError({options.out.empty() ? "run.output" : "--out", 0, 0},
                       directory.string() + " exists and is not a directory");
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "pois: " << e.what() << "\n";
    return exit_failure;
  }
  // The copy in the run directory names the directory it was written to.
  loaded->experiment->set_output_directory(directory.string());

  ConsoleProgress progress(stdout);
  try {
    RunOutcome o = run_experiment(*loaded->experiment, directory, options.quiet ? nullptr : &progress);
    std::printf("%s: %zu iterations, %zu episodes, %zu steps in %.2f s; last mean return %.2f\nrun directory: %s\n",
                o.status.c_str(), o.iterations, o.episodes, o.timesteps, o.wall_s, o.last_return_mean,
                directory.string().c_str());
    return o.status == "complete" ? exit_success : exit_failure;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::cerr << "pois: run failed: " << e.what() << "\n"
              << "run directory (incomplete, see summary.json): " << directory.string() << "\n";
    return exit_failure;
  }
}

int validate_command(const std::string& manifest, const std::vector<std::string>& overrides) {
  try {
    auto loaded = load(manifest, overrides);
    std::printf("%s: valid (%s)\n", manifest.c_str(), loaded->experiment->description().c_str());
    return exit_success;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "pois: " << e.what() << "\n";
    return exit_failure;
  }
}

}  // namespace pois::app
