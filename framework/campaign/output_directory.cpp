#include "campaign/output_directory.hpp"

#include <limits>

#include "core/errors.hpp"

namespace pois::campaign {

namespace fs = std::filesystem;

RunLock lock_output_directory(const std::string& out, const std::string& command) {
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw InputError({"--out", 0, 0}, out + " exists and is not a directory");
  fs::create_directories(out, ec);
  if (ec) throw InputError({"--out", 0, 0}, "cannot create " + out + ": " + ec.message());
  return RunLock::acquire(out, command);
}

std::optional<Campaign> enclosing_campaign(const fs::path& dir) {
  std::error_code ec;
  fs::path at = fs::absolute(dir, ec).lexically_normal();
  if (ec) return std::nullopt;
  if (!at.has_filename()) at = at.parent_path();  // "a/b/" -> "a/b"
  // A study above wins over a sweep below it (a curve's directory looks like a sweep's).
  std::optional<Campaign> found;
  for (;;) {
    if (fs::is_regular_file(at / study_marker, ec)) return Campaign{at, "study"};
    if (!found && (fs::is_regular_file(at / sweep_marker, ec) ||
                   (fs::is_regular_file(at / "aggregate.csv", ec) && fs::is_directory(at / "seed-1", ec))))
      found = Campaign{at, "sweep"};
    if (at == at.root_path() || at.parent_path() == at) return found;
    at = at.parent_path();
  }
}

void refuse_sweep_in_study(const std::string& out) {
  const auto c = enclosing_campaign(out);
  if (c && c->kind == "study")
    throw InputError({"--out", 0, 0}, out + " is inside the study directory " + c->directory.string() +
                                          " (its study.toml); a sweep there would mix its seeds with the "
                                          "study's: give a directory outside it");
}

void check_seed_range(std::uint64_t base, std::int64_t seeds) {
  if (seeds < 1) throw InputError({"--seeds", 0, 0}, "must be at least 1");
  constexpr auto most = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (base > most || static_cast<std::uint64_t>(seeds) - 1 > most - base)
    throw InputError({"--seeds", 0, 0}, std::to_string(seeds) + " seeds from run.seed " +
                                            std::to_string(base) + " go past the largest seed, " +
                                            std::to_string(most) +
                                            " (run.seed + seeds - 1 must be at most that)");
}

fs::path seed_directory(const fs::path& dir, std::uint64_t seed) {
  return dir / ("seed-" + std::to_string(seed));
}

}  // namespace pois::campaign
