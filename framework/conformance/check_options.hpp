// What a conformance run may vary: sizes of the checks, the seed, and how to count
// allocations (the executable provides the counter; see allocation_hook.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace pois::conformance {

// Counts the allocations of every thread between start() and stop().
struct AllocationCounter {
  void (*start)() = nullptr;
  long (*stop)() = nullptr;  // allocations since start()
  // True when the counter sees the allocations of loaded plugins too (malloc interposed).
  bool (*interposed)() = nullptr;
};

struct CheckOptions {
  std::size_t steps = 100;  // environment episodes end after this many steps at most
  std::size_t lanes = 3;    // lanes of the lane-independence check
  std::uint64_t seed = 1;
  AllocationCounter allocations;
  // Algorithms: the experiment they are checked in (check_algorithm.hpp); empty: a small default.
  std::filesystem::path manifest;
};

}  // namespace pois::conformance
