#include "mountain_car_continuous.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
