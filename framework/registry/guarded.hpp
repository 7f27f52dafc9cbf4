// Host-side wrappers around plugin components: every call is forwarded inside a
// try/catch, so an exception thrown by a plugin becomes a ComponentError naming the
// plugin and the component while the plugin's code is still loaded. Zero cost when
// nothing throws; the sampler calls them once per lane step, not per episode step.
#pragma once

#include <memory>
#include <string>

#include "pois/algorithm.hpp"
#include "pois/component.hpp"
#include "pois/distribution.hpp"
#include "pois/divergence.hpp"
#include "pois/environment.hpp"
#include "pois/optimization.hpp"
#include "pois/policy.hpp"
#include "pois/value_function.hpp"

namespace pois {

// Wraps `inner` (of kind `kind`) so that its exceptions name `origin` ("plugin/component").
// The wrapper owns `inner`, which owns its library.
std::shared_ptr<Component> guard_component(Kind kind, std::shared_ptr<Component> inner, std::string origin);

// The same for an algorithm ("plugin/algorithm"). An EpisodeError becomes a ComponentError
// naming the episode; a RankFailure (the ranks' agreement that one failed) passes as it is.
std::shared_ptr<Algorithm> guard_algorithm(std::shared_ptr<Algorithm> inner, std::string origin);

// The origin string of a guarded component, or empty.
std::string component_origin(const Component& c);

}  // namespace pois
