// Sutton's acrobot (Sutton 1996; Sutton and Barto, "Reinforcement Learning", the "book"
// dynamics of gym's Acrobot, which keep the dtheta1^2 term) with a continuous torque on
// the second joint:
//
//   action a in [-1, 1]; torque = torque_limit * clip(a, -1, 1), held over the step
//   one classical RK4 step of length dt; then angles wrapped to [-pi, pi), velocities
//   clipped to [-4 pi, 4 pi] and [-9 pi, 9 pi]
//   angles: theta1 of link 1 from hanging straight down, theta2 of link 2 relative to link 1
//   observation (cos th1, sin th1, cos th2, sin th2, th1_dot, th2_dot)
//   terminal when the tip is above the line one link length over the pivot,
//   -cos th1 - cos(th1 + th2) > 1 (post-step state); reward -1 per non-terminal step and
//   0 on the terminating step (as gym)
//   initial state: each of (th1, th2, th1_dot, th2_dot) uniform in [-0.1, 0.1]
// Both links share mass, length, centre-of-mass distance and moment of inertia.
#pragma once

#include <array>

#include <pois/environment.hpp>

namespace pois::analytic_plugin {

class Acrobot {
 public:
  using State = std::array<double, 4>;  // th1, th2, th1_dot, th2_dot

  static ParamSchema schema();
  explicit Acrobot(const Params& params);

  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }

  void reset(Rng& rng, double* observation);
  Transition step(const double* action, Rng& rng, double* observation);

  const State& state() const { return state_; }
  void set_state(const State& s, double* observation = nullptr);
  // Kinetic plus potential energy (zero height at the pivot), for sanity checks.
  double energy(const State& s) const;
  // d/dt of the state under a constant torque.
  State derivative(const State& s, double torque) const;
  // The render hook (pois/render.hpp): both links from the pivot, the goal height.
  void draw(Scene& scene) const;

  static constexpr double max_velocity_1 = 4.0 * 3.14159265358979323846;
  static constexpr double max_velocity_2 = 9.0 * 3.14159265358979323846;

 private:
  void write_observation(double* observation) const;

  double mass_, length_, com_, inertia_, gravity_, dt_, torque_limit_;
  State state_{};
  Box observation_space_, action_space_;
};

}  // namespace pois::analytic_plugin
