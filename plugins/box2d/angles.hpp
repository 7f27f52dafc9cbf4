// Small numeric helpers shared by the Box2D tasks.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pois::box2d_plugin {

// Wraps an angle to (-pi, pi]; Box2D's body and joint angles accumulate turns.
inline double wrap_angle(double a) {
  double r = std::remainder(a, 2.0 * std::numbers::pi);
  if (r <= -std::numbers::pi) r += 2.0 * std::numbers::pi;
  return r;
}

// The paper's action convention: the policy acts in [-1, 1], the task applies
// clip(limit * a, -limit, limit). NaN is passed through so callers can refuse it.
inline double scaled_action(double a, double limit) {
  return std::clamp(limit * a, -limit, limit);
}

}  // namespace pois::box2d_plugin
