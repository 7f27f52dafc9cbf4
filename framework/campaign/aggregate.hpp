// Aggregation over a campaign's runs, read through run/run_record.hpp: the per-iteration
// aggregate.csv of a sweep or curve, and each run's value at a budget (what final.csv and
// the statistics take).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

namespace pois::campaign {

// Per iteration up to `most_rows`: the mean over the runs of their mean returns and its 95%
// Student-t interval (K - 1 degrees of freedom), written to `file`, at most as many rows as
// the shortest run has. Two passes over the runs' progress.csv files keep one table in
// memory, whatever the number of runs.
void write_aggregate(const std::filesystem::path& file, const std::vector<std::filesystem::path>& runs,
                     std::size_t most_rows);

// A run's return_mean at iteration `iteration` (1-based), with its cumulative episodes;
// nullopt when progress.csv has no whole row there.
struct RowValue {
  double return_mean = 0;
  double episodes = 0;
};
std::optional<RowValue> value_at(const std::filesystem::path& run, std::size_t iteration);

}  // namespace pois::campaign
