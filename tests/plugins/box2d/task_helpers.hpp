// Shared helpers of the box2d task tests.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "pois/params.hpp"

namespace box2d_test {

// A task from its schema's defaults, with `overrides` applied.
template <class T>
T make(std::vector<std::pair<std::string, pois::ParamValue>> overrides = {}) {
  pois::Params p = pois::Params::defaults(T::schema());
  for (auto& [name, value] : overrides) p.set(name, std::move(value));
  return T(p);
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

}  // namespace box2d_test
