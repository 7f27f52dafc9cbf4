// Acrobot (rllab DoublePendulumEnv): two links hanging from a static pivot, a motor
// torque at the elbow only; reward minus the distance from the tip to the upright target.
#pragma once

#include <box2d/box2d.h>

#include <memory>

#include "pois/environment.hpp"
#include "svg_render.hpp"
#include "world_building.hpp"
#include "world_memory.hpp"

namespace pois::box2d_plugin {

struct AcrobotState {
  double theta1 = 0.0, theta2 = 0.0;  // absolute link angles, 0 hanging, counter-clockwise
  double theta1_dot = 0.0, theta2_dot = 0.0;
};

class Acrobot {
 public:
  static constexpr double link_width = 0.1;

  static ParamSchema schema();
  explicit Acrobot(const Params& params);

  // (sin th1, cos th1, th1_dot, sin th2, cos th2, th2_dot), rllab's order.
  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }
  void reset(Rng& rng, double* observation);
  Transition step(const double* action, Rng& rng, double* observation);

  // Test and tool hook: starts an episode in `s` (a fresh world) and writes its observation.
  void set_state(const AcrobotState& s, double* observation);
  // The window and marks of the task's pictures (docs/environments.md), and the render
  // hook (pois/render.hpp) that draws the world in them.
  static SvgView view();
  void draw(Scene& scene) const;
  AcrobotState state() const;
  b2Vec2 tip() const;
  const b2World& world() const { return *world_; }
  const b2Body* link1() const { return link1_; }
  const b2Body* link2() const { return link2_; }

 private:
  void observe(double* observation) const;
  double link_length_, link_mass_, torque_limit_, gravity_;
  SolverSettings solver_;
  WorldMemory world_;
  b2Body* link1_ = nullptr;
  b2Body* link2_ = nullptr;
  b2RevoluteJoint* elbow_ = nullptr;
  Box observation_space_ = Box::unbounded(6), action_space_ = Box::symmetric(1, 1.0);
};

}  // namespace pois::box2d_plugin
