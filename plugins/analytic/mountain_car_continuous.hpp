// The classic continuous mountain car (Moore 1990, in the form of gym's
// MountainCarContinuous):
//
//   action a in [-1, 1]; u = clip(a, -1, 1)
//   v' = clip(v + power * u - gravity * cos(3 x), -max_speed, max_speed)
//   x' = clip(x + v', min_position, max_position); at the left wall with v' < 0, v' = 0
//   terminal when x' >= goal_position (and v' >= 0, as gym)
//   reward 100 on the terminating step, minus 0.1 u^2 every step (the clipped action:
//   the penalty is on the force actually applied, so it stays bounded)
//   observation (x, v); initial x ~ U[-0.6, -0.4], v = 0
#pragma once

#include <array>

#include <pois/environment.hpp>

namespace pois::analytic_plugin {

class MountainCarContinuous {
 public:
  using State = std::array<double, 2>;  // position, velocity

  static ParamSchema schema();
  explicit MountainCarContinuous(const Params& params);

  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }

  void reset(Rng& rng, double* observation);
  Transition step(const double* action, Rng& rng, double* observation);

  const State& state() const { return state_; }
  void set_state(const State& s, double* observation = nullptr);
  // The render hook (pois/render.hpp): gym's track height 0.45 sin(3x) + 0.55, the car, the goal.
  void draw(Scene& scene) const;

  static constexpr double min_position = -1.2, max_position = 0.6;

 private:
  double power_, gravity_, max_speed_, goal_position_, goal_reward_, action_cost_;
  State state_{};
  Box observation_space_, action_space_;
};

}  // namespace pois::analytic_plugin
