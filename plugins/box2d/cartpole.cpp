#include "cartpole.hpp"

#include <cmath>
#include <limits>

#include "angles.hpp"

namespace pois::box2d_plugin {

ParamSchema CartPole::schema() {
  ParamSchema s;
  CartPoleWorld::declare(s);
  s.real("x_limit", 2.4, "the episode ends when |x| exceeds this (m)")
      .range(0.0, 100.0, true, false)
      .real("angle_limit", 0.2, "the episode ends when |theta| exceeds this (rad)")
      .range(0.0, 3.141592653589793, true, false);
  return s;
}

CartPole::CartPole(const Params& p)
    : world_(p), x_limit_(p.real("x_limit")), angle_limit_(p.real("angle_limit")) {}

void CartPole::reset(Rng& rng, double* observation) {
  // rllab: 0.05 * (max_cart_pos 2.4, max_cart_speed 4, max_pole_angle 0.2, max_pole_speed 4).
  CartPoleState s;
  s.x = rng.uniform(-0.12, 0.12);
  s.x_dot = rng.uniform(-0.2, 0.2);
  s.theta = rng.uniform(-0.01, 0.01);
  s.theta_dot = rng.uniform(-0.2, 0.2);
  set_state(s, observation);
}

void CartPole::set_state(const CartPoleState& s, double* observation) {
  world_.build(s);
  world_.state().write(observation);
}

Transition CartPole::step(const double* action, Rng&, double* observation) {
  const double force = scaled_action(action[0], world_.force_limit());
  if (std::isnan(force)) {
    world_.state().write(observation);
    return {std::numeric_limits<double>::quiet_NaN(), true};
  }
  world_.advance(force);
  const CartPoleState s = world_.state();
  s.write(observation);
  const bool done = std::abs(s.x) > x_limit_ || std::abs(s.theta) > angle_limit_;
  if (done) return {0.0, true};
  return {10.0 - (1.0 - std::cos(s.theta)) - 1e-5 * force * force, false};
}

}  // namespace pois::box2d_plugin

namespace pois::box2d_plugin {

SvgView CartPole::view() {
  return {-3.0,
          3.0,
          -0.5,
          2.5,
          100.0,
          "",
          {{SvgMark::vertical_line, -2.4, 0.0, "x = -2.4"}, {SvgMark::vertical_line, 2.4, 0.0, "x = 2.4"}}};
}

void CartPole::draw(Scene& scene) const {
  draw_task(world_.world(), view(), world_.time_step(), scene);
}

}  // namespace pois::box2d_plugin
