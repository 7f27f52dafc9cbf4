// Mountain Car (rllab MountainCarEnv): a free box car on a static chain track
// y = 1 - cos(pi x / 2), x in [-2, 2]; the push along the car's own axis is weaker than
// gravity on the steep parts, so the car must rock to reach x >= 0.6.
#pragma once

#include <box2d/box2d.h>

#include <memory>

#include "pois/environment.hpp"
#include "svg_render.hpp"
#include "world_building.hpp"
#include "world_memory.hpp"

namespace pois::box2d_plugin {

// The car body's full planar state (its centre).
struct MountainCarState {
  double x = 0.0, y = 0.05, angle = 0.0;
  double x_dot = 0.0, y_dot = 0.0, angle_dot = 0.0;
};

class MountainCar {
 public:
  static constexpr double car_half_width = 0.2, car_half_height = 0.1;
  static constexpr double track_half_width = 2.0;
  static constexpr int track_vertices = 201;

  static ParamSchema schema();
  explicit MountainCar(const Params& params);

  // (x, x_dot) of the car's centre.
  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }
  void reset(Rng& rng, double* observation);
  Transition step(const double* action, Rng& rng, double* observation);

  // Test and tool hook: starts an episode in `s` (a fresh world) and writes its observation.
  void set_state(const MountainCarState& s, double* observation);
  // The window and marks of the task's pictures (docs/environments.md), and the render
  // hook (pois/render.hpp) that draws the world in them.
  static SvgView view();
  void draw(Scene& scene) const;
  MountainCarState state() const;
  const b2World& world() const { return *world_; }
  double car_mass() const { return car_->GetMass(); }

 private:
  void observe(double* observation) const;
  double car_mass_, car_friction_, track_friction_, force_limit_, gravity_, goal_x_;
  bool continuous_physics_;
  SolverSettings solver_;
  WorldMemory world_;
  b2Body* car_ = nullptr;
  Box observation_space_ = Box::unbounded(2), action_space_ = Box::symmetric(1, 1.0);
};

}  // namespace pois::box2d_plugin
