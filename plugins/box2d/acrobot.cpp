#include "acrobot.hpp"

#include <cmath>
#include <limits>

#include "angles.hpp"

namespace pois::box2d_plugin {

ParamSchema Acrobot::schema() {
  ParamSchema s;
  s.real("link_length", 1.0, "length of each link (m); the target is (0, 2 * link_length)")
      .range(0.01, 20.0)  // shorter links are degenerate Box2D polygons (an assertion)
      .real("link_mass", 0.5, "mass of each link (kg); the 0.1 m wide links' density follows")
      .range(0.0, 1000.0, true, false)
      .real("torque_limit", 50.0, "largest elbow motor torque (N m); torque = clip(limit * a)")
      .range(0.0, 1e5, true, false);
  declare_solver_params(s, 0.01, 20, 20, 2, 10.0);
  return s;
}

Acrobot::Acrobot(const Params& p)
    : link_length_(p.real("link_length")),
      link_mass_(p.real("link_mass")),
      torque_limit_(p.real("torque_limit")),
      gravity_(p.real("gravity")),
      solver_(solver_settings(p)) {
  set_state(AcrobotState{}, nullptr);
}

void Acrobot::reset(Rng& rng, double* observation) {
  // rllab draws (pos1, pos2, v1, v2) ~ N(0, diag(0.1, 0.1, 0.01, 0.01)^2) in this order.
  AcrobotState s;
  s.theta1 = rng.normal(0.0, 0.1);
  s.theta2 = rng.normal(0.0, 0.1);
  s.theta1_dot = rng.normal(0.0, 0.01);
  s.theta2_dot = rng.normal(0.0, 0.01);
  set_state(s, observation);
}

void Acrobot::set_state(const AcrobotState& s, double* observation) {
  const WorldMemory::Building building = world_.rebuild(gravity_);
  b2World& w = *world_;
  const float L = static_cast<float>(link_length_);
  const FixtureStyle style{static_cast<float>(link_mass_ / (link_width * link_length_)), 0.2f, -1};

  b2Body* pivot = add_body(w, b2_staticBody, b2Vec2_zero, 0.0f);
  // Each link's body origin is its upper hinge; its rectangle hangs from there.
  link1_ = add_body(w, b2_dynamicBody, b2Vec2_zero, static_cast<float>(s.theta1));
  add_box(link1_, 0.5f * static_cast<float>(link_width), 0.5f * L, b2Vec2(0.0f, -0.5f * L), style);
  const b2Vec2 elbow = link1_->GetWorldPoint(b2Vec2(0.0f, -L));
  link2_ = add_body(w, b2_dynamicBody, elbow, static_cast<float>(s.theta2));
  add_box(link2_, 0.5f * static_cast<float>(link_width), 0.5f * L, b2Vec2(0.0f, -0.5f * L), style);

  b2RevoluteJointDef shoulder;
  shoulder.Initialize(pivot, link1_, b2Vec2_zero);
  w.CreateJoint(&shoulder);
  b2RevoluteJointDef elbow_def;
  elbow_def.Initialize(link1_, link2_, elbow);
  elbow_def.enableMotor = true;
  elbow_ = static_cast<b2RevoluteJoint*>(w.CreateJoint(&elbow_def));

  const float w1 = static_cast<float>(s.theta1_dot);
  set_velocity_about(link1_, b2Vec2_zero, b2Vec2_zero, w1);
  set_velocity_about(link2_, elbow, b2Cross(w1, elbow), static_cast<float>(s.theta2_dot));
  prime_world(w, solver_);
  if (observation) observe(observation);
}

Transition Acrobot::step(const double* action, Rng&, double* observation) {
  const double torque = scaled_action(action[0], torque_limit_);
  if (std::isnan(torque)) {
    observe(observation);
    return {std::numeric_limits<double>::quiet_NaN(), true};
  }
  // rllab's torque control: a motor driven towards an unreachable speed, its torque capped
  // at |torque|, so it applies exactly that torque between the links.
  elbow_->SetMotorSpeed(torque > 0.0 ? 1e5f : -1e5f);
  elbow_->SetMaxMotorTorque(static_cast<float>(std::abs(torque)));
  step_world(*world_, solver_, [] {});
  observe(observation);
  const b2Vec2 d = tip() - b2Vec2(0.0f, static_cast<float>(2.0 * link_length_));
  return {-std::hypot(static_cast<double>(d.x), static_cast<double>(d.y)), false};
}

b2Vec2 Acrobot::tip() const {
  return link2_->GetWorldPoint(b2Vec2(0.0f, static_cast<float>(-link_length_)));
}

AcrobotState Acrobot::state() const {
  return {wrap_angle(link1_->GetAngle()), wrap_angle(link2_->GetAngle()), link1_->GetAngularVelocity(),
          link2_->GetAngularVelocity()};
}

void Acrobot::observe(double* o) const {
  const double a1 = link1_->GetAngle(), a2 = link2_->GetAngle();
  o[0] = std::sin(a1);
  o[1] = std::cos(a1);
  o[2] = link1_->GetAngularVelocity();
  o[3] = std::sin(a2);
  o[4] = std::cos(a2);
  o[5] = link2_->GetAngularVelocity();
}

}  // namespace pois::box2d_plugin

namespace pois::box2d_plugin {

SvgView Acrobot::view() {
  return {-2.5, 2.5, -2.5, 2.5, 80.0, "", {{SvgMark::point, 0.0, 2.0, "target (0, 2)"}}};
}

void Acrobot::draw(Scene& scene) const {
  draw_task(*world_, view(), time_step(solver_), scene);
}

}  // namespace pois::box2d_plugin
