// The one check of an algorithm's components against its declared slots.
#pragma once

#include <string>
#include <vector>

#include "pois/algorithm.hpp"

namespace pois {

// Every declared slot is filled with a component of a declared kind (optional ones may be
// empty), families match (a slot's declared family; each divergence the behavioural
// distribution's family). `name` is the algorithm's, for messages. Throws SlotMismatch.
POIS_API void validate_components(const std::string& name, Behaviour behaviour,
                                  const std::vector<SlotInfo>& slots, const AlgorithmComponents& components);
inline void validate_components(const std::string& name, const AlgorithmSpec& spec,
                                const AlgorithmComponents& components) {
  validate_components(name, spec.behaviour, spec.slots, components);
}

}  // namespace pois
