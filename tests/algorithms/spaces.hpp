// The context of a policy or controller in tests: `obs` unbounded observations, `act`
// actions in [-1, 1].
#pragma once

#include <cstddef>
#include <pois/component.hpp>

namespace pois::testing {

inline Context spaces(std::size_t obs, std::size_t act) {
  Context c;
  c.observation_space = Box::unbounded(obs);
  c.action_space = Box::symmetric(act, 1.0);
  return c;
}

}  // namespace pois::testing
