#include "campaign/experiment_match.hpp"

#include <sstream>

#include "core/errors.hpp"
#include "core/regular_file.hpp"
#include "manifest/document.hpp"
#include "manifest/resolve.hpp"

namespace pois::campaign {

namespace fs = std::filesystem;

namespace {

// The first line where two texts differ, as "`a` in the run, `b` in the plan".
std::string first_difference(const std::string& run, const std::string& plan) {
  std::istringstream a(run), b(plan);
  std::string la, lb, section;
  for (;;) {
    const bool ha = static_cast<bool>(std::getline(a, la)), hb = static_cast<bool>(std::getline(b, lb));
    if (!ha && !hb) return "";
    if (!ha) la = "(nothing)";
    if (!hb) lb = "(nothing)";
    if (la != lb)
      return (section.empty() ? "" : section + " ") + "'" + la + "' in the run, '" + lb + "' in the plan";
    if (!la.empty() && la.front() == '[') section = la;
  }
}

}  // namespace

ExperimentMatch::ExperimentMatch() = default;
ExperimentMatch::~ExperimentMatch() = default;

Registry& ExperimentMatch::registry(const std::vector<fs::path>& directories) {
  auto& r = registries_[directories];
  if (!r) r = std::make_unique<Registry>(directories);
  return *r;
}

std::string ExperimentMatch::planned(const fs::path& manifest, const Overrides& overrides,
                                     std::uint64_t seed) {
  ManifestDocument doc = ManifestDocument::parse_file(manifest);
  for (const auto& a : overrides.with("run.seed", std::to_string(seed)).assignments()) doc.apply_override(a);
  return results_toml(resolve_manifest(doc, registry(plugin_directories(doc))));
}

std::string ExperimentMatch::recorded(const fs::path& run) {
  // Only a regular file (a link to one is followed: this reads): a FIFO would block the command.
  const fs::path file = run / "manifest.toml";
  const ManifestDocument doc = ManifestDocument::parse_string(read_regular_file(file, Links::follow),
                                                              file.string(), run.empty() ? "." : run);
  return results_toml(resolve_manifest(doc, registry(plugin_directories(doc))));
}

void ExperimentMatch::check(const fs::path& manifest, const Overrides& overrides, std::uint64_t seed,
                            const fs::path& run, const std::string& who) {
  std::error_code ec;
  if (!fs::exists(run / "manifest.toml", ec)) return;
  std::string recorded_toml;
  try {
    recorded_toml = recorded(run);
  } catch (const InputError& e) {
    throw InputError(e.where(), e.message() + "\n  (the manifest.toml of " + who +
                                    ", which this command would keep or resume; remove " + run.string() +
                                    " to run it again)");
  }
  const std::string plan = planned(manifest, overrides, seed);
  if (recorded_toml == plan) return;
  throw InputError({(run / "manifest.toml").string(), 0, 0},
                   who + " was run as another experiment than this command plans (" +
                       first_difference(recorded_toml, plan) +
                       "); keeping it would mix experiments: remove " + run.string() +
                       " to run it again, or use another --out");
}

}  // namespace pois::campaign
