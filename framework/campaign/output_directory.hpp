// The directory a campaign writes (--out of `pois sweep` and `pois study`): made, locked,
// marked as a sweep's or a study's, and its seed directories. Campaigns do not nest: a
// sweep is refused inside a study's directory, and a single run inside either (its seeds
// would mix with runs the campaign did not plan).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "run/run_lock.hpp"

namespace pois::campaign {

// The files that mark a directory as a campaign's.
inline constexpr const char* sweep_marker = "sweep.txt";   // written by `pois sweep`
inline constexpr const char* study_marker = "study.toml";  // the plan `pois study` writes

// OUT (--out) of a command that writes many runs: made when missing, refused when it is
// not a directory, and locked for `command` so that one such command at a time writes it.
// Throws InputError naming --out.
RunLock lock_output_directory(const std::string& out, const std::string& command);

// The nearest directory at or above `dir` that a sweep or study wrote (its marker, or a
// finished sweep's aggregate.csv beside seed directories), with what it is ("sweep" or
// "study"); nullopt when there is none.
struct Campaign {
  std::filesystem::path directory;
  std::string kind;
};
std::optional<Campaign> enclosing_campaign(const std::filesystem::path& dir);

// Throws InputError naming --out when `out` is or lies inside a study's directory.
void refuse_sweep_in_study(const std::string& out);

// Throws InputError naming --seeds unless `seeds` >= 1 and run.seed values base ..
// base + seeds - 1 all fit a TOML integer (at most 2^63 - 1).
void check_seed_range(std::uint64_t base, std::int64_t seeds);

// DIR/seed-<s>.
std::filesystem::path seed_directory(const std::filesystem::path& dir, std::uint64_t seed);

}  // namespace pois::campaign
