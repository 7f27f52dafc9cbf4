#include "cartpole_classic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pois::analytic_plugin {

ParamSchema CartPoleClassic::schema() {
  return ParamSchema()
      .real("cart_mass", 1.0, "cart mass (kg)")
      .greater_than(0)
      .at_most(1e3)
      .real("pole_mass", 0.1, "pole mass (kg)")
      .greater_than(0)
      .at_most(1e3)
      .real("half_length", 0.5, "half the pole length (m)")
      .greater_than(0)
      .at_most(1e2)
      .real("gravity", 9.8, "gravitational acceleration (m/s^2)")
      .range(0, 100)
      .real("force_limit", 10.0, "force (N) applied for action 1; force = force_limit * clip(a, -1, 1)")
      .greater_than(0)
      .at_most(1e4)
      .real("dt", 0.02, "Euler time step (s)")
      .range(0, 1, true, false)
      .real("x_limit", 2.4, "terminates when |x| exceeds this (m)")
      .greater_than(0)
      .real("theta_limit_deg", 12.0, "terminates when |theta| exceeds this (degrees)")
      .range(0, 180, true, false)
      .real("init_range", 0.05, "each initial state component is uniform in [-init_range, init_range]")
      .range(0, 1);
}

CartPoleClassic::CartPoleClassic(const Params& p)
    : gravity_(p.real("gravity")),
      pole_mass_(p.real("pole_mass")),
      half_length_(p.real("half_length")),
      pole_mass_length_(p.real("pole_mass") * p.real("half_length")),
      inv_total_mass_(1.0 / (p.real("cart_mass") + p.real("pole_mass"))),
      force_limit_(p.real("force_limit")),
      dt_(p.real("dt")),
      x_limit_(p.real("x_limit")),
      theta_limit_(p.real("theta_limit_deg") * std::numbers::pi / 180.0),
      init_range_(p.real("init_range")),
      observation_space_(Box::unbounded(4)),
      action_space_(Box::symmetric(1, 1.0)) {}

void CartPoleClassic::reset(Rng& rng, double* observation) {
  State s;
  for (double& v : s) v = rng.uniform(-init_range_, init_range_);
  set_state(s, observation);
}

void CartPoleClassic::set_state(const State& s, double* observation) {
  state_ = s;
  if (observation) std::copy(s.begin(), s.end(), observation);
}

}  // namespace pois::analytic_plugin

namespace pois::analytic_plugin {

void CartPoleClassic::draw(Scene& scene) const {
  const double x = state_[0], theta = state_[2];
  const double limit = std::min(x_limit_, 10.0), pole = 2.0 * half_length_;
  scene.window(-limit - 0.6, limit + 0.6, -0.4, std::max(pole, 0.5) + 0.4);
  scene.time_step = dt_;
  scene.hairline({-limit - 0.6, 0.0, limit + 0.6, 0.0}, 0x888888);
  scene.hairline({-limit, -0.4, -limit, pole + 0.4}, 0xc0392b, true);
  scene.hairline({limit, -0.4, limit, pole + 0.4}, 0xc0392b, true);
  scene.polygon({x - 0.25, 0.0, x + 0.25, 0.0, x + 0.25, 0.15, x - 0.25, 0.15}, 0x4c78a8);
  // theta = 0 is upright, positive clockwise (towards +x) as in gym.
  scene.bar({x, 0.15, x + pole * std::sin(theta), 0.15 + pole * std::cos(theta)}, 0.03, 0xf58518);
  scene.circle(x, 0.15, 0.03, 0xffffff);
}

}  // namespace pois::analytic_plugin
