// Cart-Pole balancing (rllab CartpoleEnv): keep the pole within 0.2 rad of upright and
// the cart within 2.4 m of the centre.
#pragma once

#include "cart_pole_world.hpp"
#include "pois/environment.hpp"
#include "svg_render.hpp"

namespace pois::box2d_plugin {

class CartPole {
 public:
  static ParamSchema schema();
  explicit CartPole(const Params& params);

  // (x, x_dot, theta, theta_dot); theta wrapped to (-pi, pi].
  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }
  void reset(Rng& rng, double* observation);
  Transition step(const double* action, Rng& rng, double* observation);

  // Test and tool hook: starts an episode in `s` (a fresh world) and writes its observation.
  void set_state(const CartPoleState& s, double* observation);
  // The window and marks of the task's pictures (docs/environments.md), and the render
  // hook (pois/render.hpp) that draws the world in them.
  static SvgView view();
  void draw(Scene& scene) const;
  const CartPoleWorld& model() const { return world_; }

 private:
  CartPoleWorld world_;
  double x_limit_, angle_limit_;
  Box observation_space_ = Box::unbounded(4), action_space_ = Box::symmetric(1, 1.0);
};

}  // namespace pois::box2d_plugin
