#include "mountain_car.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "angles.hpp"

namespace pois::box2d_plugin {

ParamSchema MountainCar::schema() {
  ParamSchema s;
  s.real("car_mass", 0.4, "car mass (kg); the 0.4 x 0.2 m car's density follows")
      .range(0.0, 1000.0, true, false)
      .real("car_friction", 0.0005, "friction coefficient of the car (mixed with the track's by sqrt)")
      .range(0.0, 10.0)
      .real("track_friction", 0.2, "friction coefficient of the track")
      .range(0.0, 10.0)
      .real("force_limit", 1.0, "largest push along the car's axis (N); force = clip(limit * a)")
      .range(0.0, 1e4, true, false)
      .real("goal_x", 0.6, "the episode ends (success) when the car's x reaches this (m)")
      .range(-2.0, 2.0, true, true)
      .boolean("continuous_physics", true,
               "Box2D time-of-impact sub-stepping of car-track contacts (rllab: on; off is ~3.5x faster)");
  declare_solver_params(s, 0.05, 8, 3, 1, 10.0);
  return s;
}

MountainCar::MountainCar(const Params& p)
    : car_mass_(p.real("car_mass")),
      car_friction_(p.real("car_friction")),
      track_friction_(p.real("track_friction")),
      force_limit_(p.real("force_limit")),
      gravity_(p.real("gravity")),
      goal_x_(p.real("goal_x")),
      continuous_physics_(p.boolean("continuous_physics")),
      solver_(solver_settings(p)) {
  // The default state overlaps the track, so this creates a contact, and with it Box2D's
  // process-wide contact registry (b2Contact::s_registers, filled on first use), here on
  // the constructing thread rather than racily when lanes first step in parallel.
  set_state(MountainCarState{}, nullptr);
}

void MountainCar::reset(Rng& rng, double* observation) {
  // rllab: the car starts at (0, 0.05) (slightly into the track; the first steps push it
  // out) with an x-velocity uniform in [-1, 1].
  MountainCarState s;
  s.x_dot = rng.uniform(-1.0, 1.0);
  set_state(s, observation);
}

void MountainCar::set_state(const MountainCarState& s, double* observation) {
  const WorldMemory::Building building = world_.rebuild(gravity_);
  b2World& w = *world_;
  w.SetContinuousPhysics(continuous_physics_);

  // rllab's sine_chain: body at (0, 1), vertices (0.02 i, sin((i/100 - 1/2) pi)), |i| <= 100.
  b2Body* track = add_body(w, b2_staticBody, b2Vec2(0.0f, 1.0f), 0.0f);
  constexpr int m = (track_vertices - 1) / 2;
  std::array<b2Vec2, track_vertices> v;
  // Box2D 2.4 chains are one-sided (they collide on the right of each edge's direction),
  // so the vertices run from right to left to face up; pybox2d 2.3's were two-sided.
  for (int i = -m; i <= m; ++i)
    v[static_cast<std::size_t>(m - i)] =
        b2Vec2(static_cast<float>(track_half_width * i / m),
               static_cast<float>(std::sin((static_cast<double>(i) / m - 0.5) * std::numbers::pi)));
  b2ChainShape chain;
  const b2Vec2 before = v.front() + (v.front() - v[1]);
  const b2Vec2 after = v.back() + (v.back() - v[track_vertices - 2]);
  chain.CreateChain(v.data(), track_vertices, before, after);
  b2FixtureDef track_def;
  track_def.shape = &chain;
  track_def.friction = static_cast<float>(track_friction_);
  track->CreateFixture(&track_def);

  car_ = add_body(w, b2_dynamicBody, b2Vec2(static_cast<float>(s.x), static_cast<float>(s.y)),
                  static_cast<float>(s.angle));
  const double area = 4.0 * car_half_width * car_half_height;
  add_box(car_, static_cast<float>(car_half_width), static_cast<float>(car_half_height), b2Vec2_zero,
          FixtureStyle{static_cast<float>(car_mass_ / area), static_cast<float>(car_friction_), 0});
  car_->SetLinearVelocity(b2Vec2(static_cast<float>(s.x_dot), static_cast<float>(s.y_dot)));
  car_->SetAngularVelocity(static_cast<float>(s.angle_dot));

  prime_world(w, solver_);
  if (observation) observe(observation);
}

Transition MountainCar::step(const double* action, Rng&, double* observation) {
  const double force = scaled_action(action[0], force_limit_);
  if (std::isnan(force)) {
    observe(observation);
    return {std::numeric_limits<double>::quiet_NaN(), true};
  }
  const b2Vec2 local(static_cast<float>(force), 0.0f);
  step_world(*world_, solver_,
             [&] { car_->ApplyForce(car_->GetWorldVector(local), car_->GetWorldCenter(), true); });
  observe(observation);
  const b2Vec2 p = car_->GetPosition();
  const bool done = p.x >= goal_x_ || std::abs(p.x) >= track_half_width;
  return {-1.0 + p.y, done};
}

MountainCarState MountainCar::state() const {
  const b2Vec2 p = car_->GetPosition(), v = car_->GetLinearVelocity();
  return {p.x, p.y, wrap_angle(car_->GetAngle()), v.x, v.y, car_->GetAngularVelocity()};
}

void MountainCar::observe(double* o) const {
  o[0] = car_->GetPosition().x;
  o[1] = car_->GetLinearVelocity().x;
}

}  // namespace pois::box2d_plugin

namespace pois::box2d_plugin {

SvgView MountainCar::view() {
  return {-2.2, 2.2, -0.3, 2.3, 120.0, "", {{SvgMark::vertical_line, 0.6, 0.0, "goal x = 0.6"}}};
}

void MountainCar::draw(Scene& scene) const {
  draw_task(*world_, view(), time_step(solver_), scene);
}

}  // namespace pois::box2d_plugin
