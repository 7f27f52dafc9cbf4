#include "mountain_car_continuous.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace pois::analytic_plugin {

ParamSchema MountainCarContinuous::schema() {
  return ParamSchema()
      .real("power", 0.0015, "velocity change per step for action 1")
      .greater_than(0)
      .at_most(1)
      .real("gravity", 0.0025, "velocity change per step is -gravity * cos(3 x)")
      .range(0, 1)
      .real("max_speed", 0.07, "velocity is clipped to [-max_speed, max_speed]")
      .greater_than(0)
      .at_most(10)
      .real("goal_position", 0.45, "terminates when the position reaches this")
      .range(-0.4, 0.6, true, false)  // right of the start region [-0.6, -0.4]
      .real("goal_reward", 100.0, "reward on reaching the goal")
      .range(0, 1e6)
      .real("action_cost", 0.1, "per-step penalty is action_cost * clip(a, -1, 1)^2")
      .range(0, 1e3);
}

MountainCarContinuous::MountainCarContinuous(const Params& p)
    : power_(p.real("power")),
      gravity_(p.real("gravity")),
      max_speed_(p.real("max_speed")),
      goal_position_(p.real("goal_position")),
      goal_reward_(p.real("goal_reward")),
      action_cost_(p.real("action_cost")),
      observation_space_{Eigen::Vector2d(min_position, -max_speed_),
                         Eigen::Vector2d(max_position, max_speed_)},
      action_space_(Box::symmetric(1, 1.0)) {
  if (goal_position_ <= -0.4)
    throw ParamError("goal_position", "must lie right of the start region (> -0.4)");
}

void MountainCarContinuous::reset(Rng& rng, double* observation) {
  set_state({rng.uniform(-0.6, -0.4), 0.0}, observation);
}

Transition MountainCarContinuous::step(const double* action, Rng& /*rng*/, double* observation) {
  const double u = std::clamp(action[0], -1.0, 1.0);
  double x = state_[0], v = state_[1];
  v = std::clamp(v + power_ * u - gravity_ * std::cos(3.0 * x), -max_speed_, max_speed_);
  x = std::clamp(x + v, min_position, max_position);
  if (x == min_position && v < 0.0) v = 0.0;
  state_ = {x, v};
  observation[0] = x;
  observation[1] = v;
  const bool terminal = x >= goal_position_ && v >= 0.0;
  return {(terminal ? goal_reward_ : 0.0) - action_cost_ * u * u, terminal};
}

void MountainCarContinuous::set_state(const State& s, double* observation) {
  state_ = s;
  if (observation) {
    observation[0] = s[0];
    observation[1] = s[1];
  }
}

}  // namespace pois::analytic_plugin

namespace pois::analytic_plugin {

void MountainCarContinuous::draw(Scene& scene) const {
  const auto height = [](double x) { return 0.45 * std::sin(3.0 * x) + 0.55; };
  scene.window(min_position - 0.05, max_position + 0.05, -0.05, 1.15);
  Shape track;
  track.kind = Shape::polyline;
  track.stroke = 0x555555;
  for (int i = 0; i <= 90; ++i) {
    const double x = min_position + (max_position - min_position) * i / 90.0;
    track.points.push_back(x);
    track.points.push_back(height(x));
  }
  scene.shapes.push_back(std::move(track));
  const double g = goal_position_, gy = height(g);
  scene.hairline({g, gy, g, gy + 0.15}, 0xc0392b);
  scene.polygon({g, gy + 0.15, g + 0.06, gy + 0.13, g, gy + 0.11}, 0xe45756);
  // The car: a box along the slope, its base on the track.
  const double x = state_[0], y = height(x), a = std::atan(1.35 * std::cos(3.0 * x));
  const double c = std::cos(a), s = std::sin(a), w = 0.06, h = 0.035;
  const auto at = [&](double u, double v) {
    return std::array<double, 2>{x + c * u - s * v, y + s * u + c * v};
  };
  const auto p0 = at(-w, 0.01), p1 = at(w, 0.01), p2 = at(w, 0.01 + h), p3 = at(-w, 0.01 + h);
  scene.polygon({p0[0], p0[1], p1[0], p1[1], p2[0], p2[1], p3[0], p3[1]}, 0x4c78a8);
}

}  // namespace pois::analytic_plugin
