#include "double_inverted_pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "angles.hpp"

namespace pois::box2d_plugin {

namespace {
constexpr double pi = std::numbers::pi;

// A solid capsule (cylinder of length h plus two hemispheres of radius r).
double capsule_mass(double r, double h, double rho) {
  return rho * (pi * r * r * h + 4.0 / 3.0 * pi * r * r * r);
}
// Its moment of inertia about an axis through its centre, perpendicular to its own axis.
double capsule_inertia(double r, double h, double rho) {
  const double mc = rho * pi * r * r * h, ms = rho * 4.0 / 3.0 * pi * r * r * r;
  return mc * (r * r / 4.0 + h * h / 12.0) + ms * (2.0 * r * r / 5.0 + h * h / 4.0 + 3.0 * h * r / 8.0);
}
double clip10(double v) {
  return std::clamp(v, -10.0, 10.0);
}
}  // namespace

ParamSchema DoubleInvertedPendulum::schema() {
  ParamSchema s;
  s.real("pole_length", 0.6, "length of each pole (m); mass and inertia follow MuJoCo's capsules")
      .range(0.0, 20.0, true, false)
      .real("force_limit", 500.0, "largest force on the cart (N): MuJoCo's gear; force = clip(limit * a)")
      .range(0.0, 1e5, true, false)
      .real("joint_damping", 0.05, "viscous damping of the slider and both hinges (N s/m, N m s/rad)")
      .range(0.0, 1e3)
      .real("x_limit", 10.0, "the slider's travel limit |x| (m)")
      .range(0.0, 1e3, true, false);
  declare_solver_params(s, 0.01, 8, 3, 2, 9.81);
  return s;
}

DoubleInvertedPendulum::DoubleInvertedPendulum(const Params& p)
    : pole_length_(p.real("pole_length")),
      cart_mass_(capsule_mass(cart_radius, 2.0 * cart_half_length, density)),
      pole_mass_(capsule_mass(pole_radius, pole_length_, density)),
      pole_inertia_(capsule_inertia(pole_radius, pole_length_, density)),
      force_limit_(p.real("force_limit")),
      damping_(p.real("joint_damping")),
      x_limit_(p.real("x_limit")),
      gravity_(p.real("gravity")),
      solver_(solver_settings(p)) {
  set_state(DoublePendulumState{}, nullptr);
}

void DoubleInvertedPendulum::reset(Rng& rng, double* observation) {
  // rllab: qpos[1] = (rand - 0.5) * 40 deg, everything else 0.
  DoublePendulumState s;
  s.q1 = (rng.uniform() - 0.5) * 40.0 / 180.0 * pi;
  set_state(s, observation);
}

void DoubleInvertedPendulum::set_state(const DoublePendulumState& s, double* observation) {
  const WorldMemory::Building building = world_.rebuild(gravity_);
  b2World& w = *world_;
  const float L = static_cast<float>(pole_length_), pr = static_cast<float>(pole_radius);
  const FixtureStyle shape_only{0.0f, 0.2f, -1};  // drawing only: nothing collides (MuJoCo contype 0)

  b2Body* rail = add_body(w, b2_staticBody, b2Vec2_zero, 0.0f);
  add_box(rail, 1.0f, 0.02f, b2Vec2_zero, shape_only);

  cart_ = add_body(w, b2_dynamicBody, b2Vec2(static_cast<float>(s.x), 0.0f), 0.0f);
  add_box(cart_, static_cast<float>(cart_half_length), static_cast<float>(cart_radius), b2Vec2_zero,
          shape_only);
  add_circle(cart_, static_cast<float>(cart_radius), b2Vec2(static_cast<float>(-cart_half_length), 0.0f),
             shape_only);
  add_circle(cart_, static_cast<float>(cart_radius), b2Vec2(static_cast<float>(cart_half_length), 0.0f),
             shape_only);
  b2MassData cart_mass{static_cast<float>(cart_mass_), b2Vec2_zero, 1.0f};
  cart_->SetMassData(&cart_mass);

  // Box2D angles are counter-clockwise; MuJoCo's hinges about +y turn clockwise here.
  const float a1 = static_cast<float>(-s.q1), a2 = static_cast<float>(-(s.q1 + s.q2));
  const b2Vec2 hinge1(static_cast<float>(s.x), 0.0f);
  auto make_pole = [&](b2Vec2 origin, float angle) {
    b2Body* pole = add_body(w, b2_dynamicBody, origin, angle);
    add_box(pole, pr, 0.5f * L, b2Vec2(0.0f, 0.5f * L), shape_only);
    add_circle(pole, pr, b2Vec2_zero, shape_only);
    add_circle(pole, pr, b2Vec2(0.0f, L), shape_only);
    const double c = 0.5 * pole_length_;  // centre of mass above the hinge
    b2MassData m{static_cast<float>(pole_mass_), b2Vec2(0.0f, static_cast<float>(c)),
                 static_cast<float>(pole_inertia_ + pole_mass_ * c * c)};  // about the body origin
    pole->SetMassData(&m);
    return pole;
  };
  pole1_ = make_pole(hinge1, a1);
  const b2Vec2 hinge2 = pole1_->GetWorldPoint(b2Vec2(0.0f, L));
  pole2_ = make_pole(hinge2, a2);

  b2PrismaticJointDef slide;
  slide.Initialize(rail, cart_, b2Vec2_zero, b2Vec2(1.0f, 0.0f));
  slide.localAnchorB = b2Vec2_zero;  // translation measured from the rail centre, not the start
  slide.enableLimit = true;
  slide.lowerTranslation = static_cast<float>(-x_limit_);
  slide.upperTranslation = static_cast<float>(x_limit_);
  slider_ = static_cast<b2PrismaticJoint*>(w.CreateJoint(&slide));
  b2RevoluteJointDef h1;
  h1.Initialize(cart_, pole1_, hinge1);
  h1.referenceAngle = 0.0f;  // joint angles measured from upright, not from the start
  hinge1_ = static_cast<b2RevoluteJoint*>(w.CreateJoint(&h1));
  b2RevoluteJointDef h2;
  h2.Initialize(pole1_, pole2_, hinge2);
  h2.referenceAngle = 0.0f;
  hinge2_ = static_cast<b2RevoluteJoint*>(w.CreateJoint(&h2));

  const b2Vec2 v_cart(static_cast<float>(s.x_dot), 0.0f);
  const float w1 = static_cast<float>(-s.q1_dot), w2 = static_cast<float>(-(s.q1_dot + s.q2_dot));
  cart_->SetLinearVelocity(v_cart);
  set_velocity_about(pole1_, hinge1, v_cart, w1);
  set_velocity_about(pole2_, hinge2, v_cart + b2Cross(w1, hinge2 - hinge1), w2);
  prime_world(w, solver_);
  if (observation) observe(observation);
}

Transition DoubleInvertedPendulum::step(const double* action, Rng&, double* observation) {
  const double force = scaled_action(action[0], force_limit_);
  if (std::isnan(force)) {
    observe(observation);
    return {std::numeric_limits<double>::quiet_NaN(), true};
  }
  const float c = static_cast<float>(damping_);
  step_world(*world_, solver_, [&] {
    // Joint damping as explicit generalized forces -c * qdot on each joint's coordinate.
    const float slide_force = static_cast<float>(force) - c * cart_->GetLinearVelocity().x;
    cart_->ApplyForceToCenter(b2Vec2(slide_force, 0.0f), true);
    const float t1 = -c * (pole1_->GetAngularVelocity() - cart_->GetAngularVelocity());
    pole1_->ApplyTorque(t1, true);
    cart_->ApplyTorque(-t1, true);
    const float t2 = -c * (pole2_->GetAngularVelocity() - pole1_->GetAngularVelocity());
    pole2_->ApplyTorque(t2, true);
    pole1_->ApplyTorque(-t2, true);
  });
  observe(observation);
  const DoublePendulumState s = state();
  const b2Vec2 t = tip();
  const double x = t.x, y = t.y;
  const double reward = 10.0 - (0.01 * x * x + (y - 2.0) * (y - 2.0)) -
                        (1e-3 * s.q1_dot * s.q1_dot + 5e-3 * s.q2_dot * s.q2_dot);
  return {reward, y <= 1.0};
}

b2Vec2 DoubleInvertedPendulum::tip() const {
  return pole2_->GetWorldPoint(b2Vec2(0.0f, static_cast<float>(pole_length_)));
}

DoublePendulumState DoubleInvertedPendulum::state() const {
  return {cart_->GetPosition().x,
          -wrap_angle(hinge1_->GetJointAngle()),
          -wrap_angle(hinge2_->GetJointAngle()),
          cart_->GetLinearVelocity().x,
          -static_cast<double>(hinge1_->GetJointSpeed()),
          -static_cast<double>(hinge2_->GetJointSpeed())};
}

void DoubleInvertedPendulum::observe(double* o) const {
  const DoublePendulumState s = state();
  o[0] = s.x;
  o[1] = std::sin(s.q1);
  o[2] = std::sin(s.q2);
  o[3] = std::cos(s.q1);
  o[4] = std::cos(s.q2);
  o[5] = clip10(s.x_dot);
  o[6] = clip10(s.q1_dot);
  o[7] = clip10(s.q2_dot);
  // Constraint forces of the last world step: the slider's limit force along its axis and
  // the hinges' limit torques (MuJoCo's qfrc_constraint; the hinges have no limits, so 0).
  const float inv_dt = 1.0f / solver_.dt;
  o[8] = clip10(b2Dot(slider_->GetReactionForce(inv_dt), slider_->GetLocalAxisA()));
  o[9] = clip10(-static_cast<double>(hinge1_->GetReactionTorque(inv_dt)));
  o[10] = clip10(-static_cast<double>(hinge2_->GetReactionTorque(inv_dt)));
}

}  // namespace pois::box2d_plugin

namespace pois::box2d_plugin {

SvgView DoubleInvertedPendulum::view() {
  return {
      -1.5,
      1.5,
      -0.5,
      2.3,
      160.0,
      "",
      {{SvgMark::point, 0.0, 2.0, "target y = 2"}, {SvgMark::horizontal_line, 0.0, 1.0, "ends: tip y <= 1"}}};
}

void DoubleInvertedPendulum::draw(Scene& scene) const {
  draw_task(*world_, view(), time_step(solver_), scene);
}

}  // namespace pois::box2d_plugin
