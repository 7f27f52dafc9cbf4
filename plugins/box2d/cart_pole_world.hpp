// The cart-pole world of rllab's cartpole.xml.mako, shared by the balancing and the
// swing-up tasks: a 1 x 1 m^2-area cart on a prismatic joint to a static track, and a
// pole hinged at the cart's top centre; pole and track never collide (group -1).
#pragma once

#include <box2d/box2d.h>

#include <memory>

#include "pois/params.hpp"
#include "world_building.hpp"
#include "world_memory.hpp"

namespace pois::box2d_plugin {

struct CartPoleState {
  double x = 0.0;          // cart centre, m
  double x_dot = 0.0;      // m/s
  double theta = 0.0;      // pole angle, 0 upright, counter-clockwise positive, rad
  double theta_dot = 0.0;  // rad/s

  // The tasks' observation (x, x_dot, theta, theta_dot).
  void write(double* observation) const {
    observation[0] = x;
    observation[1] = x_dot;
    observation[2] = theta;
    observation[3] = theta_dot;
  }
};

class CartPoleWorld {
 public:
  // rllab's cart: 4/sqrt(12) x 3/sqrt(12) m (area 1); pole 0.1 m wide.
  static constexpr double cart_width = 1.1547005383792515;
  static constexpr double cart_height = 0.8660254037844386;
  static constexpr double pole_width = 0.1;

  // Declares cart_mass, pole_mass, pole_length, force_limit, wrap_angle and the solver settings.
  static void declare(ParamSchema& schema);
  explicit CartPoleWorld(const Params& params);

  // Replaces the world by a fresh one in `s` (velocities consistent with the hinge).
  void build(const CartPoleState& s);
  // Applies `force` (N, already clipped) horizontally at the cart centre for one
  // environment step.
  void advance(double force);
  // Current state; theta wrapped to (-pi, pi] unless `wrap_angle` is false (then the
  // body's angle, which accumulates whole turns, as rllab observes it).
  CartPoleState state() const;

  double force_limit() const { return force_limit_; }
  double time_step() const { return box2d_plugin::time_step(solver_); }
  const b2World& world() const { return *world_; }
  b2Body* cart() const { return cart_; }
  b2Body* pole() const { return pole_; }

 private:
  double cart_mass_, pole_mass_, pole_length_, force_limit_, gravity_;
  bool wrap_angle_;
  SolverSettings solver_;
  WorldMemory world_;
  b2Body* cart_ = nullptr;
  b2Body* pole_ = nullptr;
};

}  // namespace pois::box2d_plugin
