// Allocation counting by interposition: allocation_hook.cpp defines malloc, calloc,
// realloc, free and the aligned variants in the executable that links it, forwarding to
// glibc. Being the executable's (exported) definitions, they are the ones every loaded
// library binds to, plugins' operator new included (libstdc++'s ends in malloc). They count
// only between start and stop, so the cost elsewhere is one relaxed load per call.
#pragma once

#include "conformance/check_options.hpp"

namespace pois::conformance {

AllocationCounter interposed_allocation_counter();

}  // namespace pois::conformance
