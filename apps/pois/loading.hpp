// Building an experiment from a manifest file (or the embedded default), shared by the
// commands that run, resume and evaluate.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/regular_file.hpp"
#include "manifest/resolve.hpp"
#include "registry/registry.hpp"
#include "run/experiment.hpp"
#include "run/run_lock.hpp"

namespace pois::app {

struct Loaded {
  std::unique_ptr<Registry> registry;  // outlives everything made from its libraries
  ResolvedManifest manifest;
  std::unique_ptr<Experiment> experiment;
  std::string name;  // manifest stem
};

// Throws InputError for bad manifests or overrides. `manifest` empty: the default experiment.
std::unique_ptr<Loaded> load_experiment(const std::string& manifest,
                                        const std::vector<std::string>& overrides);

// The same from a run directory's manifest.toml, read only when it is a regular file (and,
// with Links::refuse, not a symbolic link): InputError naming it otherwise.
std::unique_ptr<Loaded> load_run_experiment(const std::filesystem::path& directory,
                                            const std::vector<std::string>& overrides, Links links);

// Throws InputError unless `directory` holds a run (manifest.toml and progress.csv).
std::filesystem::path require_run_directory(const std::string& directory);

// Where `pois run` writes: --out, else run.output, else runs/<name>-<date-time>[-k].
std::filesystem::path new_run_directory(const std::string& out, const Loaded& loaded);
// Locks `directory` for a new run (the lock a RunDirectory takes); refuses a non-directory and, without
// `force`, a directory that already holds a run (InputError at --out or run.output).
RunLock lock_new_run(const std::filesystem::path& directory, bool from_out_flag, bool force);
// Throws InputError at the flag unless every --set of a resume is one it may change.
void check_resume_overrides(const std::vector<std::string>& overrides);

}  // namespace pois::app
