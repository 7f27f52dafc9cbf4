// The slots the built-in algorithms declare, for an algorithm's spec(): each with its
// manifest table name, kinds, default component and description.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pois/algorithm.hpp"

namespace pois::slots {

// [policy]: a diagonal-gaussian action policy (the host evaluates its densities).
inline SlotInfo gaussian_policy(std::string description = "stochastic differentiable policy pi_theta(a|s)") {
  return {"policy", {Kind::action_policy}, "", "", std::move(description), std::string(diagonal_gaussian)};
}

// [policy]: a deterministic controller; `optional` when the algorithm itself never calls
// it (it serves the sampler).
inline SlotInfo controller(std::string description = "deterministic controller a = u_theta(s)",
                           bool optional = true) {
  return {"policy", {Kind::controller}, "", "", std::move(description), "", optional};
}

// [hyperpolicy]: gaussian/diagonal-gaussian by default.
inline SlotInfo hyperpolicy(
    std::string description = "distribution nu_rho over the controller's parameters") {
  return {
      "hyperpolicy", {Kind::parameter_distribution}, "gaussian", "diagonal-gaussian", std::move(description)};
}

// [divergence]: a gaussian divergence by default ("renyi", "kl").
inline SlotInfo divergence(std::string component, std::string description) {
  return {"divergence", {Kind::divergence}, "gaussian", std::move(component), std::move(description)};
}

// [step]: a step rule (or an optimizer as well) of the linesearch plugin by default.
inline SlotInfo step(std::vector<Kind> kinds, std::string component, std::string description) {
  return {"step", std::move(kinds), "linesearch", std::move(component), std::move(description)};
}

// [value_function]: a critic of the critics plugin by default.
inline SlotInfo critic(std::string component, std::string description, bool optional = false) {
  return {
      "value_function", {Kind::value_function}, "critics", std::move(component), std::move(description), "",
      optional};
}

}  // namespace pois::slots
