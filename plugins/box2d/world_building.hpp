// What every Box2D task shares: solver settings declared as parameters, a world
// configured the paper's way (no sleeping), and fixture helpers.
#pragma once

#include <box2d/box2d.h>

#include <memory>

#include "pois/params.hpp"

namespace pois::box2d_plugin {

struct SolverSettings {
  float dt = 0.05f;             // one world step, seconds
  int velocity_iterations = 8;  // Box2D's velocity solver passes per world step
  int position_iterations = 3;  // Box2D's position solver passes per world step
  int steps_per_env_step = 1;   // world steps per environment step (rllab's frame_skip)
};

// Declares dt, velocity_iterations, position_iterations, steps_per_env_step and gravity
// with a task's defaults and ranges.
// Simulated seconds per environment step.
inline double time_step(const SolverSettings& s) {
  return double(s.dt) * s.steps_per_env_step;
}

void declare_solver_params(ParamSchema& schema, double dt, int velocity_iterations, int position_iterations,
                           int steps_per_env_step, double gravity);
SolverSettings solver_settings(const Params& params);

// One environment step's worth of world steps; `before_each` runs before every world step
// (Box2D clears applied forces after each step, so forces are applied each time).
template <class F>
void step_world(b2World& world, const SolverSettings& s, F&& before_each) {
  for (int k = 0; k < s.steps_per_env_step; ++k) {
    before_each();
    world.Step(s.dt, s.velocity_iterations, s.position_iterations);
  }
}

// A zero-length step: finds and evaluates the first broad-phase pairs and contacts
// without integrating anything (velocities, positions and warm-start state unchanged), so
// their memory is taken at reset and not by the first environment step.
inline void prime_world(b2World& world, const SolverSettings& s) {
  world.Step(0.0f, s.velocity_iterations, s.position_iterations);
}

struct FixtureStyle {
  float density = 0.0f;
  float friction = 0.2f;  // Box2D's (and pybox2d's) default
  int16 group = 0;        // -1: never collides with other group -1 fixtures
};

// A rectangle of half extents (hx, hy) centred at `centre` in body coordinates.
b2Fixture* add_box(b2Body* body, float hx, float hy, b2Vec2 centre, const FixtureStyle& style);
b2Fixture* add_circle(b2Body* body, float radius, b2Vec2 centre, const FixtureStyle& style);

b2Body* add_body(b2World& world, b2BodyType type, b2Vec2 position, float angle);

// Sets a body's velocity from the velocity of a reference point `p` (world coordinates)
// and the angular velocity: v_centre = v_p + w x (centre - p).
void set_velocity_about(b2Body* body, b2Vec2 p, b2Vec2 v_p, float w);

}  // namespace pois::box2d_plugin
