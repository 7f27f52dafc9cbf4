// What `pois sweep` and `pois-mpi sweep` share (defined in sweep_command.cpp): whether a
// seed's run is complete, and OUT/aggregate.csv over seeds first_seed .. first_seed + seeds - 1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace pois::app {

bool seed_run_complete(const std::filesystem::path& run, std::size_t iterations);
void write_sweep_aggregate(const std::filesystem::path& out, std::uint64_t first_seed, std::uint64_t seeds);

}  // namespace pois::app
