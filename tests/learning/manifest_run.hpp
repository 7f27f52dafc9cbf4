// Drives a manifest through the framework's C++ API as `pois run` does (parse, --set
// overrides, resolve, build the Experiment, run_experiment into a scratch directory) and
// keeps what tests compare: every iteration's record and the final parameters.
#pragma once

#include <unistd.h>

#include <Eigen/Core>
#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "manifest/document.hpp"
#include "manifest/resolve.hpp"
#include "registry/registry.hpp"
#include "run/experiment.hpp"
#include "run/run_loop.hpp"

namespace pois::testing {

inline std::filesystem::path manifest_path(const std::string& name) {
  return std::filesystem::path(POIS_MANIFEST_DIR) / name;
}

struct ManifestRun {
  ResolvedManifest manifest;
  Eigen::VectorXd initial_parameters;  // behavioural parameters of the first batch
  Eigen::VectorXd final_parameters;    // behavioural parameters of the last batch
  std::vector<IterationRecord> records;
  RunOutcome outcome;
};

class RecordingObserver final : public RunObserver {
 public:
  explicit RecordingObserver(std::vector<IterationRecord>& out) : out_(out) {}
  void on_iteration(const IterationRecord& r) override { out_.push_back(r); }

 private:
  std::vector<IterationRecord>& out_;
};

// A scratch run directory, removed with the object.
class ScratchDirectory {
 public:
  ScratchDirectory() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("pois-test-run-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
  }
  ~ScratchDirectory() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The resolved manifest and the built experiment, with the registry that owns their
// plugin libraries declared first so it is destroyed last.
struct BuiltManifest {
  std::unique_ptr<Registry> registry;
  ResolvedManifest manifest;
  std::unique_ptr<Experiment> experiment;
};

inline std::unique_ptr<BuiltManifest> build_manifest(const std::filesystem::path& path,
                                                     const std::vector<std::string>& overrides = {}) {
  auto built = std::make_unique<BuiltManifest>();
  ManifestDocument doc = ManifestDocument::parse_file(path);
  for (const auto& o : overrides) doc.apply_override(o);
  built->registry = std::make_unique<Registry>(plugin_directories(doc));
  built->manifest = resolve_manifest(doc, *built->registry);
  built->experiment = std::make_unique<Experiment>(built->manifest);
  return built;
}

// Runs the manifest to completion; `directory` (if given) receives the run's files.
inline ManifestRun run_manifest(const std::filesystem::path& path, const std::vector<std::string>& overrides,
                                const std::filesystem::path* directory = nullptr) {
  auto built = build_manifest(path, overrides);
  ManifestRun run;
  run.manifest = built->manifest;
  run.initial_parameters = built->experiment->algorithm().parameters();
  RecordingObserver observer(run.records);
  ScratchDirectory scratch;
  run.outcome = run_experiment(*built->experiment, directory ? *directory : scratch.path(), &observer);
  run.final_parameters = built->experiment->algorithm().parameters();
  return run;
}

}  // namespace pois::testing
