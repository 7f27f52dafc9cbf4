// Shared helpers of the mujoco task tests.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mujoco_environment.hpp"
#include "pois/params.hpp"

namespace mujoco_test {

inline pois::Params params_of(const pois::ParamSchema& schema,
                              std::vector<std::pair<std::string, pois::ParamValue>> overrides = {}) {
  pois::Params p = pois::Params::defaults(schema);
  for (auto& [name, value] : overrides) p.set(name, std::move(value));
  return p;
}

// A task's lane-batched environment from its schema's defaults, with `overrides` applied.
template <class T>
std::unique_ptr<pois::mujoco_plugin::MujocoEnvironment<T>> make(
    std::size_t lanes = 1, std::vector<std::pair<std::string, pois::ParamValue>> overrides = {}) {
  pois::Context context;
  context.lanes = lanes;
  return std::make_unique<pois::mujoco_plugin::MujocoEnvironment<T>>(
      params_of(T::schema(), std::move(overrides)), context);
}

// FNV-1a over the bytes of doubles.
struct Hash {
  std::uint64_t h = 1469598103934665603ULL;
  void add(double v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ULL;
  }
};

}  // namespace mujoco_test
