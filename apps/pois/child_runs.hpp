// What `pois sweep`, `pois study` and `pois-mpi sweep` share: their output directory and
// seeds, the seed directories, and the aggregate of finished seeds (their child processes:
// child_pool.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "run/run_lock.hpp"

namespace pois::app {

// OUT (--out) of a command that writes many runs: made when missing, refused when it is
// not a directory, and locked for `command` so that one such command at a time writes it.
// Throws InputError naming --out.
RunLock lock_output_directory(const std::string& out, const std::string& command);

// Throws InputError naming --seeds unless `seeds` >= 1 and run.seed values base ..
// base + seeds - 1 all fit a TOML integer (at most 2^63 - 1).
void check_seed_range(std::uint64_t base, std::int64_t seeds);

// Whether one of the overrides (--set key=value) sets `key`, read as apply_override reads it.
bool overrides_set(const std::vector<std::string>& overrides, const std::string& key);

// Throws InputError naming the flag when an override (--set) sets run.output: a sweep
// gives seed s the directory OUT/seed-<s>.
void refuse_output_override(const std::vector<std::string>& overrides);

// DIR/seed-<s>.
std::filesystem::path seed_directory(const std::filesystem::path& dir, std::uint64_t seed);

// A run that finished (status "complete") with at least `iterations` rows.
bool is_complete(const std::filesystem::path& run, std::size_t iterations);

// Per iteration up to `most_rows`: the mean over the runs of their mean returns and its 95%
// Student-t interval (K - 1 degrees of freedom), written to `file`. Two passes over the
// runs' progress.csv files keep one table in memory, whatever the number of runs.
void write_aggregate(const std::filesystem::path& file, const std::vector<std::filesystem::path>& runs,
                     std::size_t most_rows);

// A number as a CSV cell: %.10g, empty for NaN.
std::string csv_number(double v);
// Text as a CSV cell (RFC 4180): quoted, inner quotes doubled, when it holds a comma,
// quote or line break (a curve's label may: "PPO, linear critic").
std::string csv_text(const std::string& text);

}  // namespace pois::app
