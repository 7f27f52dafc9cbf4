#include "world_building.hpp"

namespace pois::box2d_plugin {

void declare_solver_params(ParamSchema& schema, double dt, int velocity_iterations, int position_iterations,
                           int steps_per_env_step, double gravity) {
  schema.real("dt", dt, "duration of one Box2D world step (s)")
      .range(0.0, 0.5, true, false)
      .integer("velocity_iterations", velocity_iterations, "Box2D velocity solver iterations per world step")
      .range(1, 1000)
      .integer("position_iterations", position_iterations, "Box2D position solver iterations per world step")
      .range(1, 1000)
      .integer("steps_per_env_step", steps_per_env_step, "world steps per environment step (frame skip)")
      .range(1, 1000)
      .real("gravity", gravity, "magnitude of the downward gravity (m/s^2)")
      .range(0.0, 100.0);
}

SolverSettings solver_settings(const Params& p) {
  SolverSettings s;
  s.dt = static_cast<float>(p.real("dt"));
  s.velocity_iterations = static_cast<int>(p.integer("velocity_iterations"));
  s.position_iterations = static_cast<int>(p.integer("position_iterations"));
  s.steps_per_env_step = static_cast<int>(p.integer("steps_per_env_step"));
  return s;
}

namespace {
b2Fixture* add_shape(b2Body* body, const b2Shape& shape, const FixtureStyle& style) {
  b2FixtureDef def;
  def.shape = &shape;
  def.density = style.density;
  def.friction = style.friction;
  def.filter.groupIndex = style.group;
  return body->CreateFixture(&def);
}
}  // namespace

b2Fixture* add_box(b2Body* body, float hx, float hy, b2Vec2 centre, const FixtureStyle& style) {
  b2PolygonShape shape;
  shape.SetAsBox(hx, hy, centre, 0.0f);
  return add_shape(body, shape, style);
}

b2Fixture* add_circle(b2Body* body, float radius, b2Vec2 centre, const FixtureStyle& style) {
  b2CircleShape shape;
  shape.m_radius = radius;
  shape.m_p = centre;
  return add_shape(body, shape, style);
}

b2Body* add_body(b2World& world, b2BodyType type, b2Vec2 position, float angle) {
  b2BodyDef def;
  def.type = type;
  def.position = position;
  def.angle = angle;
  return world.CreateBody(&def);
}

void set_velocity_about(b2Body* body, b2Vec2 p, b2Vec2 v_p, float w) {
  body->SetLinearVelocity(v_p + b2Cross(w, body->GetWorldCenter() - p));
  body->SetAngularVelocity(w);
}

}  // namespace pois::box2d_plugin
