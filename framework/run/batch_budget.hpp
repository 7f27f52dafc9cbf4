// The memory a run's batch needs, estimated before anything of that size is allocated,
// so that sizes no machine holds are refused as input (exit 2) rather than failing as
// std::bad_alloc halfway through building the run.
#pragma once

#include <cstddef>

#include "manifest/resolve.hpp"
#include "pois/component.hpp"

namespace pois {

struct BatchShape {
  std::size_t episodes = 0, horizon = 0;
  std::size_t observation_dim = 0, action_dim = 0;
  std::size_t parameters = 0;  // the policy's (action-based) or controller's parameter count
  bool record_steps = false;   // action-based: every step is kept for the offline phase
};

// Bytes of the buffers sized by the batch: the sampler's slots and the assembled batch,
// and the offline phase's per-step (A-POIS) or per-episode (P-POIS, N-POIS) arrays and
// its per-parameter vectors. A lower estimate (a component's own caches are not known),
// computed in floating point so that no product overflows.
double estimate_batch_bytes(const BatchShape& shape);

// Physical memory, or the address-space limit (ulimit -v) when that is lower.
double memory_limit_bytes();

// Throws InputError at run.episodes (or run.horizon, or the policy's table when the
// parameters alone are too many) naming the keys, when the estimate exceeds
// memory_limit_bytes(). `policy` is the run's policy or controller, just created from
// `choice`.
void check_batch_budget(const ResolvedManifest& manifest, const Context& policy_context,
                        const ComponentChoice& choice, const Component& policy);

}  // namespace pois
