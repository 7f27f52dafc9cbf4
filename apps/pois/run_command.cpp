#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "campaign/output_directory.hpp"
#include "commands.hpp"
#include "console_progress.hpp"
#include "core/count.hpp"
#include "core/errors.hpp"
#include "default_manifest.hpp"
#include "loading.hpp"
#include "manifest/document.hpp"
#include "run/run_loop.hpp"
#include "stop_signals.hpp"

namespace pois::app {

namespace fs = std::filesystem;

namespace {

std::unique_ptr<Loaded> load_document(ManifestDocument doc, std::string name,
                                      const std::vector<std::string>& overrides) {
  auto l = std::make_unique<Loaded>();
  l->name = std::move(name);
  for (const auto& o : overrides) doc.apply_override(o);
  l->registry = std::make_unique<Registry>(plugin_directories(doc));
  l->manifest = resolve_manifest(doc, *l->registry);
  l->experiment = std::make_unique<Experiment>(l->manifest);
  // Once the manifest is accepted: a refusal's message stays the first line on stderr.
  for (const auto& note : doc.notes()) std::fprintf(stderr, "pois: %s\n", note.c_str());
  return l;
}

}  // namespace

std::unique_ptr<Loaded> load_experiment(const std::string& manifest,
                                        const std::vector<std::string>& overrides) {
  if (manifest.empty())
    return load_document(
        ManifestDocument::parse_string(
            default_manifest_text, std::string("<default experiment: ") + default_manifest_name + ".toml>",
            fs::current_path()),
        default_manifest_name, overrides);
  return load_document(ManifestDocument::parse_file(manifest), fs::path(manifest).stem().string(), overrides);
}

std::unique_ptr<Loaded> load_run_experiment(const fs::path& directory,
                                            const std::vector<std::string>& overrides, Links links) {
  const fs::path file = directory / "manifest.toml";
  return load_document(ManifestDocument::parse_string(read_regular_file(file, links), file.string(),
                                                      directory.empty() ? fs::path(".") : directory),
                       file.stem().string(), overrides);
}

fs::path require_run_directory(const std::string& directory) {
  std::error_code ec;
  const fs::path d(directory);
  if (!fs::is_directory(d, ec)) throw InputError({directory, 0, 0}, "not a directory");
  if (!fs::exists(d / "manifest.toml", ec) || !fs::exists(d / "progress.csv", ec))
    throw InputError({directory, 0, 0}, "not a run directory (no manifest.toml and progress.csv)");
  return d;
}

namespace {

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

// Runs (or resumes) with signals wired to the stop flag; prints the outcome.
int execute(Loaded& loaded, RunDirectory& run_directory, bool quiet, const Checkpoint* resume,
            const fs::path& resume_path) {
  const fs::path& directory = run_directory.path();
  // The copy in the run directory names the directory it was written to.
  loaded.experiment->set_output_directory(directory.string());
  ConsoleProgress progress(stdout, live_console(stdout));
  if (resume) progress.set_resumed(directory.string(), resume->measured_iterations);
  RunControl control;
  control.stop = &install_stop_signals();
  control.stop_signal = &stop_signal_number();
  control.resume = resume;
  control.resume_path = resume_path;
  try {
    RunOutcome o = run_experiment(*loaded.experiment, run_directory, quiet ? nullptr : &progress, control);
    progress.finish();
    if (o.status == "interrupted") {
      std::printf(
          "interrupted by signal %d after iteration %zu of %lld; checkpoint %s\n"
          "continue with: pois resume %s\n",
          stop_signal(), o.iterations, static_cast<long long>(loaded.manifest.run.iterations),
          o.checkpoint.string().c_str(), directory.string().c_str());
      std::fflush(stdout);
      return 128 + stop_signal();
    }
    if (o.status == "failed") {
      std::fflush(stdout);
      std::cerr << "pois: run failed: " << o.error << "\n"
                << "run directory (see summary.json and events.jsonl): " << directory.string() << "\n";
      return exit_failure;
    }
    std::printf("%s: %s, %s, %s in %.2f s; last mean return %.2f\nrun directory: %s\n", o.status.c_str(),
                count(o.iterations, "iteration").c_str(), count(o.episodes, "episode").c_str(),
                count(o.timesteps, "step").c_str(), o.wall_s, o.last_return_mean, directory.string().c_str());
    return o.status == "complete" ? exit_success : exit_failure;
  } catch (const InputError& e) {
    progress.finish();
    std::fflush(stdout);
    std::cerr << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    progress.finish();
    std::fflush(stdout);
    std::cerr << "pois: run failed: " << e.what() << "\n"
              << "run directory (incomplete, see summary.json and events.jsonl): " << directory.string()
              << "\n";
    return exit_failure;
  }
}

}  // namespace

fs::path new_run_directory(const std::string& out, const Loaded& loaded) {
  if (!out.empty()) return out;
  if (!loaded.manifest.run.output.empty()) return loaded.manifest.run.output;
  return default_directory(loaded.name);
}

RunLock lock_new_run(const fs::path& directory, bool from_out_flag, bool force) {
  std::error_code ec;
  const std::string flag = from_out_flag ? "--out" : "run.output";
  if (fs::exists(directory, ec) && !fs::is_directory(directory, ec))
    throw InputError({flag, 0, 0}, directory.string() + " exists and is not a directory");
  // A run among a sweep's or study's seeds would be kept or aggregated as one of them.
  if (!force)
    if (const auto c = campaign::enclosing_campaign(directory))
      throw InputError({flag, 0, 0}, directory.string() + " is inside the " + c->kind + " directory " +
                                         c->directory.string() +
                                         "; choose another directory or pass --force");
  // Locked before anything is looked at or changed: --force never mixes two runs.
  RunLock lock = RunLock::acquire(directory, "run");
  if (fs::exists(directory / "progress.csv", ec) && !force)
    throw InputError({flag, 0, 0},
                     directory.string() + " already holds a run; choose another directory or pass --force");
  return lock;
}

void check_resume_overrides(const std::vector<std::string>& overrides) {
  static const char* allowed[] = {"run.iterations", "run.threads", "run.lanes", "run.checkpoint_every",
                                  "run.save_batches"};
  for (const auto& o : overrides) {
    const std::string key = ManifestDocument::override_path(o);
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok)
      throw InputError({"--set " + o, 0, 0},
                       "resume changes only run.iterations, run.threads, run.lanes, run.checkpoint_every and "
                       "run.save_batches; start a new run to change anything else");
  }
}

int run_command(const RunOptions& options) {
  std::unique_ptr<Loaded> loaded;
  std::optional<RunDirectory> run_directory;
  try {
    loaded = load_experiment(options.manifest, options.overrides);
    run_directory.emplace(
        lock_new_run(new_run_directory(options.out, *loaded), !options.out.empty(), options.force));
  } catch (...) {
    return report_error(std::current_exception());
  }
  return execute(*loaded, *run_directory, options.quiet, nullptr, {});
}

int resume_command(const ResumeOptions& options) {
  std::unique_ptr<Loaded> loaded;
  Checkpoint checkpoint;
  fs::path directory, latest;
  std::optional<RunDirectory> run_directory;
  try {
    check_resume_overrides(options.overrides);
    directory = require_run_directory(options.directory);
    // Locked before the checkpoint is read: a writer still at work is refused at once.
    run_directory.emplace(RunLock::acquire(directory, "resume"));
    latest = latest_checkpoint(directory);
    if (latest.empty())
      throw InputError({options.directory, 0, 0}, "the run has no checkpoint (checkpoints/iteration-*.ckpt)");
    checkpoint = read_checkpoint(latest);
    loaded = load_run_experiment(directory, options.overrides, Links::refuse);
  } catch (...) {
    return report_error(std::current_exception());
  }
  return execute(*loaded, *run_directory, options.quiet, &checkpoint, latest);
}

int validate_command(const std::string& manifest, const std::vector<std::string>& overrides) {
  try {
    auto loaded = load_experiment(manifest, overrides);
    std::printf("%s: valid (%s)\n", manifest.c_str(), loaded->experiment->description().c_str());
    return exit_success;
  } catch (...) {
    return report_error(std::current_exception());
  }
}

}  // namespace pois::app
