// Double Inverted Pendulum: a Box2D rebuild of rllab's MuJoCo inverted_double_pendulum
// (cart on a limited slider, two 0.6 m poles hinged in series, joint damping 0.05, gear
// 500). Masses and inertias are MuJoCo's, computed from its capsule geometry (density
// 1000); angles follow MuJoCo's sign (hinges about +y: positive tilts towards +x).
#pragma once

#include <box2d/box2d.h>

#include <memory>

#include "pois/environment.hpp"
#include "svg_render.hpp"
#include "world_building.hpp"
#include "world_memory.hpp"

namespace pois::box2d_plugin {

struct DoublePendulumState {
  double x = 0.0;             // cart, m
  double q1 = 0.0, q2 = 0.0;  // hinge angles (q2 relative to pole 1), 0 upright, rad
  double x_dot = 0.0, q1_dot = 0.0, q2_dot = 0.0;
};

class DoubleInvertedPendulum {
 public:
  static constexpr double cart_radius = 0.1, cart_half_length = 0.1;  // MuJoCo capsule
  static constexpr double pole_radius = 0.045;
  static constexpr double density = 1000.0;  // MuJoCo's default, kg/m^3

  static ParamSchema schema();
  explicit DoubleInvertedPendulum(const Params& params);

  // (x, sin q1, sin q2, cos q1, cos q2, x_dot, q1_dot, q2_dot, f_x, tau_1, tau_2): the
  // velocities and the generalized constraint forces (slider limit force, hinge limit
  // torques: Box2D joint reactions along each joint's free coordinate) clipped to +-10.
  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }
  void reset(Rng& rng, double* observation);
  Transition step(const double* action, Rng& rng, double* observation);

  // Test and tool hook: starts an episode in `s` (a fresh world) and writes its observation.
  void set_state(const DoublePendulumState& s, double* observation);
  // The window and marks of the task's pictures (docs/environments.md), and the render
  // hook (pois/render.hpp) that draws the world in them.
  static SvgView view();
  void draw(Scene& scene) const;
  DoublePendulumState state() const;
  b2Vec2 tip() const;
  const b2World& world() const { return *world_; }
  double cart_mass() const { return cart_->GetMass(); }
  double pole_mass() const { return pole1_->GetMass(); }

 private:
  void observe(double* observation) const;
  double pole_length_, cart_mass_, pole_mass_, pole_inertia_, force_limit_, damping_, x_limit_, gravity_;
  SolverSettings solver_;
  WorldMemory world_;
  b2Body* cart_ = nullptr;
  b2Body* pole1_ = nullptr;
  b2Body* pole2_ = nullptr;
  b2PrismaticJoint* slider_ = nullptr;
  b2RevoluteJoint* hinge1_ = nullptr;
  b2RevoluteJoint* hinge2_ = nullptr;
  Box observation_space_ = Box::unbounded(11), action_space_ = Box::symmetric(1, 1.0);
};

}  // namespace pois::box2d_plugin
