// Whether a run directory a campaign would keep or resume holds the experiment the plan
// asks for there: its resolved manifest.toml against the plan's manifest with its
// overrides and seed, compared as results_toml() (every key that changes the numbers;
// not run.iterations, run.threads and the other results-neutral settings). A sweep or
// study that kept a seed of another experiment would average it with the others.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "campaign/overrides.hpp"
#include "registry/registry.hpp"

namespace pois::campaign {

class ExperimentMatch {
 public:
  ExperimentMatch();
  ~ExperimentMatch();
  ExperimentMatch(const ExperimentMatch&) = delete;
  ExperimentMatch& operator=(const ExperimentMatch&) = delete;

  // Throws InputError naming `who` (e.g. "seed 3 (S/seed-3)") and the first line that
  // differs when the run in `run` was made from another experiment than `manifest` with
  // `overrides` and run.seed = `seed`. A directory without manifest.toml has nothing to
  // compare (the run never started).
  void check(const std::filesystem::path& manifest, const Overrides& overrides, std::uint64_t seed,
             const std::filesystem::path& run, const std::string& who);

  // results_toml() of the manifest with the overrides and seed.
  std::string planned(const std::filesystem::path& manifest, const Overrides& overrides, std::uint64_t seed);
  // results_toml() of a run directory's manifest.toml.
  std::string recorded(const std::filesystem::path& run);

 private:
  Registry& registry(const std::vector<std::filesystem::path>& directories);
  std::map<std::vector<std::filesystem::path>, std::unique_ptr<Registry>> registries_;
};

}  // namespace pois::campaign
