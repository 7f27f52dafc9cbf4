// What each run of a study cost: cost.csv in its directory, one row per process that worked
// on it (`command,wall_s,user_s,system_s,exit_code`, from wait4's usage), so a run resumed
// three times counts every part. The campaign's cost model (cost_model.hpp) reads them.
#pragma once

#include <filesystem>
#include <string>

#include "campaign/executor.hpp"

namespace pois::campaign {

inline constexpr const char* cost_file = "cost.csv";
inline constexpr const char* cost_header = "command,wall_s,user_s,system_s,exit_code";

struct Cost {
  double wall_s = 0, cpu_s = 0;
};

// Sums a run's cost.csv. A run without one has cost nothing yet; a damaged one is refused
// (InputError naming its line and cell), since final.csv would otherwise report a cost that
// is not the runs'.
Cost read_cost(const std::filesystem::path& run);

// Appends `end`'s row (the command it ran, its times and exit code).
void append_cost(const std::filesystem::path& run, const RunEnd& end);

}  // namespace pois::campaign
