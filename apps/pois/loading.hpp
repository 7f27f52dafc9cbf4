// Building an experiment from a manifest file (or the embedded default), shared by the
// commands that run, resume and evaluate.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "manifest/resolve.hpp"
#include "registry/registry.hpp"
#include "run/experiment.hpp"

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

// Throws InputError unless `directory` holds a run (manifest.toml and progress.csv).
std::filesystem::path require_run_directory(const std::string& directory);

}  // namespace pois::app
