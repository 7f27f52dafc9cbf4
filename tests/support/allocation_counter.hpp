// Counts every allocation of the process (malloc, calloc, realloc and the aligned
// variants, which Eigen and operator new end in) made while a function runs.
#pragma once

#include <utility>

namespace pois::testing {

// Allocations so far (counted from the start of the process).
long allocation_count();

template <class F>
long count_allocations(F&& f) {
  const long before = allocation_count();
  std::forward<F>(f)();
  return allocation_count() - before;
}

}  // namespace pois::testing
