// Inverted Pendulum, swing-up (rllab CartpoleSwingupEnv): the cart-pole world started with
// the pole hanging; reward cos(theta) per step, -100 when the cart leaves |x| <= 3.
#pragma once

#include "cart_pole_world.hpp"
#include "pois/environment.hpp"
#include "svg_render.hpp"

namespace pois::box2d_plugin {

class InvertedPendulum {
 public:
  static ParamSchema schema();
  explicit InvertedPendulum(const Params& params);

  // (x, x_dot, theta, theta_dot); theta wrapped to (-pi, pi], 0 upright.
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
  double x_limit_, termination_reward_;
  Box observation_space_ = Box::unbounded(4), action_space_ = Box::symmetric(1, 1.0);
};

}  // namespace pois::box2d_plugin
