#include "cart_pole_world.hpp"

#include "angles.hpp"

namespace pois::box2d_plugin {

void CartPoleWorld::declare(ParamSchema& schema) {
  schema.real("cart_mass", 1.0, "cart mass (kg); the cart's size is fixed, its density follows")
      .range(0.0, 1000.0, true, false)
      .real("pole_mass", 0.1, "pole mass (kg)")
      .range(0.0, 1000.0, true, false)
      .real("pole_length", 1.0, "pole length from the hinge to its tip (m)")
      .range(0.01, 20.0)  // shorter poles are degenerate Box2D polygons (an assertion)
      .real("force_limit", 10.0, "largest horizontal force on the cart (N); force = clip(limit * a)")
      .range(0.0, 1e4, true, false)
      .boolean("wrap_angle", true,
               "observe the pole angle wrapped to (-pi, pi]; false: Box2D's accumulating angle, as rllab");
  declare_solver_params(schema, 0.05, 8, 3, 1, 10.0);
}

CartPoleWorld::CartPoleWorld(const Params& p)
    : cart_mass_(p.real("cart_mass")),
      pole_mass_(p.real("pole_mass")),
      pole_length_(p.real("pole_length")),
      force_limit_(p.real("force_limit")),
      gravity_(p.real("gravity")),
      wrap_angle_(p.boolean("wrap_angle")),
      solver_(solver_settings(p)) {
  build(CartPoleState{});
}

void CartPoleWorld::build(const CartPoleState& s) {
  const WorldMemory::Building building = world_.rebuild(gravity_);
  b2World& w = *world_;
  const float ch = static_cast<float>(cart_height), cw = static_cast<float>(cart_width);
  const float pl = static_cast<float>(pole_length_), pw = static_cast<float>(pole_width);

  b2Body* track = add_body(w, b2_staticBody, b2Vec2(0.0f, -0.1f), 0.0f);
  add_box(track, 100.0f, 0.1f, b2Vec2_zero, FixtureStyle{0.0f, 0.000002f, -1});

  const float x = static_cast<float>(s.x);
  cart_ = add_body(w, b2_dynamicBody, b2Vec2(x, 0.5f * ch), 0.0f);
  add_box(cart_, 0.5f * cw, 0.5f * ch, b2Vec2_zero,
          FixtureStyle{static_cast<float>(cart_mass_ / (cart_width * cart_height)), 0.0005f, 0});

  // The pole's body origin is the hinge; its rectangle runs from the hinge to the tip.
  pole_ = add_body(w, b2_dynamicBody, b2Vec2(x, ch), static_cast<float>(s.theta));
  add_box(pole_, 0.5f * pw, 0.5f * pl, b2Vec2(0.0f, 0.5f * pl),
          FixtureStyle{static_cast<float>(pole_mass_ / (pole_width * pole_length_)), 0.000002f, -1});

  b2PrismaticJointDef slide;
  slide.Initialize(track, cart_, cart_->GetPosition(), b2Vec2(1.0f, 0.0f));
  w.CreateJoint(&slide);
  b2RevoluteJointDef hinge;
  hinge.Initialize(cart_, pole_, pole_->GetPosition());
  w.CreateJoint(&hinge);

  const b2Vec2 v_cart(static_cast<float>(s.x_dot), 0.0f);
  cart_->SetLinearVelocity(v_cart);
  set_velocity_about(pole_, pole_->GetPosition(), v_cart, static_cast<float>(s.theta_dot));
  prime_world(w, solver_);
}

void CartPoleWorld::advance(double force) {
  const b2Vec2 f(static_cast<float>(force), 0.0f);
  step_world(*world_, solver_, [&] { cart_->ApplyForce(f, cart_->GetWorldCenter(), true); });
}

CartPoleState CartPoleWorld::state() const {
  const double theta = pole_->GetAngle();
  return {cart_->GetPosition().x, cart_->GetLinearVelocity().x, wrap_angle_ ? wrap_angle(theta) : theta,
          pole_->GetAngularVelocity()};
}

}  // namespace pois::box2d_plugin
