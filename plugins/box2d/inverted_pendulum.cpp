#include "inverted_pendulum.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "angles.hpp"

namespace pois::box2d_plugin {

ParamSchema InvertedPendulum::schema() {
  ParamSchema s;
  CartPoleWorld::declare(s);
  s.real("x_limit", 3.0, "the episode ends when |x| exceeds this (m)")
      .range(0.0, 100.0, true, false)
      .real("termination_reward", -100.0, "reward of the terminating step")
      .range(-1e6, 0.0);
  return s;
}

InvertedPendulum::InvertedPendulum(const Params& p)
    : world_(p), x_limit_(p.real("x_limit")), termination_reward_(p.real("termination_reward")) {}

void InvertedPendulum::reset(Rng& rng, double* observation) {
  CartPoleState s;
  s.x = rng.uniform(-1.0, 1.0);
  s.x_dot = rng.uniform(-2.0, 2.0);
  s.theta = rng.uniform(std::numbers::pi - 1.0, std::numbers::pi + 1.0);
  s.theta_dot = rng.uniform(-3.0, 3.0);
  set_state(s, observation);
}

void InvertedPendulum::set_state(const CartPoleState& s, double* observation) {
  world_.build(s);
  world_.state().write(observation);
}

Transition InvertedPendulum::step(const double* action, Rng&, double* observation) {
  const double force = scaled_action(action[0], world_.force_limit());
  if (std::isnan(force)) {
    world_.state().write(observation);
    return {std::numeric_limits<double>::quiet_NaN(), true};
  }
  world_.advance(force);
  const CartPoleState s = world_.state();
  s.write(observation);
  if (std::abs(s.x) > x_limit_) return {termination_reward_, true};
  return {std::cos(s.theta), false};
}

}  // namespace pois::box2d_plugin

namespace pois::box2d_plugin {

SvgView InvertedPendulum::view() {
  return {-3.5,
          3.5,
          -0.5,
          2.0,
          100.0,
          "",
          {{SvgMark::vertical_line, -3.0, 0.0, "x = -3"}, {SvgMark::vertical_line, 3.0, 0.0, "x = 3"}}};
}

void InvertedPendulum::draw(Scene& scene) const {
  draw_task(world_.world(), view(), world_.time_step(), scene);
}

}  // namespace pois::box2d_plugin
