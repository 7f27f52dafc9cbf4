// The classic ODE cart-pole (Barto, Sutton and Anderson 1983, in the form of gym's
// CartPole): explicit Euler in gym's update order, a continuous force.
//
//   action a in [-1, 1]; force = force_limit * clip(a, -1, 1)
//   observation (x, x_dot, theta, theta_dot), theta = 0 upright
//   reward 1 for every step, the terminating step included (as gym), so H = 500 caps at 500
//   terminal when |x| > x_limit or |theta| > theta_limit_deg (post-step state), or on a NaN
//   state or action
//   initial state: each component uniform in [-init_range, init_range]
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <pois/environment.hpp>

namespace pois::analytic_plugin {

class CartPoleClassic {
 public:
  using State = std::array<double, 4>;  // x, x_dot, theta, theta_dot

  static ParamSchema schema();
  explicit CartPoleClassic(const Params& params);

  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }

  void reset(Rng& rng, double* observation);
  // Inline: this is the framework's per-step performance reference.
  Transition step(const double* action, Rng& /*rng*/, double* observation) {
    const double force = force_limit_ * std::clamp(action[0], -1.0, 1.0);
    const double x = state_[0], x_dot = state_[1], theta = state_[2], theta_dot = state_[3];
    const double cos_theta = std::cos(theta), sin_theta = std::sin(theta);
    const double temp = (force + pole_mass_length_ * theta_dot * theta_dot * sin_theta) * inv_total_mass_;
    const double theta_acc =
        (gravity_ * sin_theta - cos_theta * temp) /
        (half_length_ * (4.0 / 3.0 - pole_mass_ * cos_theta * cos_theta * inv_total_mass_));
    const double x_acc = temp - pole_mass_length_ * theta_acc * cos_theta * inv_total_mass_;
    // gym order: positions advance with the old velocities.
    state_[0] = x + dt_ * x_dot;
    state_[1] = x_dot + dt_ * x_acc;
    state_[2] = theta + dt_ * theta_dot;
    state_[3] = theta_dot + dt_ * theta_acc;
    observation[0] = state_[0];
    observation[1] = state_[1];
    observation[2] = state_[2];
    observation[3] = state_[3];
    // Written as "not inside" so a NaN state ends the episode; a NaN action (which makes
    // the velocities NaN first) ends it at once rather than collecting reward 1 to the
    // horizon. Non-short-circuit operators keep it branch-free.
    const bool terminal =
        !((std::abs(state_[0]) <= x_limit_) & (std::abs(state_[2]) <= theta_limit_)) | std::isnan(force);
    return {1.0, terminal};
  }

  // For tests and tools: the simulator state, and setting it directly.
  const State& state() const { return state_; }
  void set_state(const State& s, double* observation = nullptr);
  // The render hook (pois/render.hpp): track, limits, cart and pole.
  void draw(Scene& scene) const;

 private:
  double gravity_, pole_mass_, half_length_, pole_mass_length_, inv_total_mass_;
  double force_limit_, dt_, x_limit_, theta_limit_, init_range_;
  State state_{};
  Box observation_space_, action_space_;
};

}  // namespace pois::analytic_plugin
