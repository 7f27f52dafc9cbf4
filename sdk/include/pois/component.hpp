// What every plugin component is, and what the host tells a factory.
#pragma once

#include <cstddef>
#include <string_view>

#include "pois/space.hpp"

// Interfaces shared by host and plugins keep default visibility so their type
// information is one across libraries built with -fvisibility=hidden.
#if defined(__GNUC__)
#define POIS_INTERFACE __attribute__((visibility("default")))
#else
#define POIS_INTERFACE
#endif
// Functions and classes of pois's shared libraries (the algorithm toolkit,
// pois::algorithms) that plugins and the host call.
#define POIS_API POIS_INTERFACE

namespace pois {

// The slot a component fills. Names are used in manifests, listings and messages.
enum class Kind {
  environment,             // a task: spaces, reset, step
  action_policy,           // stochastic differentiable pi_theta(a|s) (A-POIS)
  controller,              // deterministic a = u_theta(s) (P-POIS)
  parameter_distribution,  // hyperpolicy nu_rho(theta) over a controller's parameters
  divergence,              // exact divergence between two members of a family
  step_rule,               // one step along a search direction (line searches, fixed, Adam)
  optimizer,               // owns the whole offline phase (NLopt)
  value_function,          // V(s, t) fitted to returns-to-go (baselines' critics)
  algorithm,               // the [algorithm] itself (pois/algorithm.hpp); fills no slot
};

inline constexpr Kind all_kinds[] = {
    Kind::environment, Kind::action_policy, Kind::controller, Kind::parameter_distribution,
    Kind::divergence,  Kind::step_rule,     Kind::optimizer,  Kind::value_function,
    Kind::algorithm};

inline constexpr std::string_view kind_name(Kind k) {
  switch (k) {
    case Kind::environment:
      return "environment";
    case Kind::action_policy:
      return "action-policy";
    case Kind::controller:
      return "controller";
    case Kind::parameter_distribution:
      return "parameter-distribution";
    case Kind::divergence:
      return "divergence";
    case Kind::step_rule:
      return "step-rule";
    case Kind::optimizer:
      return "optimizer";
    case Kind::value_function:
      return "value-function";
    case Kind::algorithm:
      return "algorithm";
  }
  return "?";
}

// Distribution families. A family fixes the layout of "distribution parameters", the
// vectors divergences compare. diagonal-gaussian over d dimensions: [mean (d); log std (d)].
inline constexpr std::string_view diagonal_gaussian = "diagonal-gaussian";

// Base of every object a plugin creates. The host owns it through a handle that keeps
// the plugin library loaded for as long as the object lives.
class POIS_INTERFACE Component {
 public:
  virtual ~Component() = default;
  Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;
};

// What the host knows when it creates a component.
struct Context {
  // Environments: independent copies this instance simulates (one sampling lane each).
  std::size_t lanes = 1;
  // Policies and controllers: the environment's spaces.
  Box observation_space;
  Box action_space;
  // Parameter distributions: the dimension of the parameter vector they sample.
  std::size_t parameter_dim = 0;
};

}  // namespace pois
