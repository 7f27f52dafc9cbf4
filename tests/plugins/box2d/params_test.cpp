// Declared parameters: every one documented and bounded, out-of-range physics refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "acrobot.hpp"
#include "cartpole.hpp"
#include "double_inverted_pendulum.hpp"
#include "inverted_pendulum.hpp"
#include "mountain_car.hpp"

using namespace pois::box2d_plugin;

namespace {

void expect_refused(const pois::ParamSchema& schema, const std::string& name, pois::ParamValue v) {
  const pois::ParamSpec* spec = schema.find(name);
  ASSERT_NE(spec, nullptr) << name << " is not declared";
  EXPECT_FALSE(spec->check(v).empty()) << name << " accepted " << pois::format_param_value(v);
}
void expect_accepted(const pois::ParamSchema& schema, const std::string& name, pois::ParamValue v) {
  const pois::ParamSpec* spec = schema.find(name);
  ASSERT_NE(spec, nullptr) << name << " is not declared";
  EXPECT_EQ(spec->check(v), "") << name;
}

void check_common(const pois::ParamSchema& s) {
  for (const auto& spec : s.specs()) {
    EXPECT_TRUE(spec.default_value.has_value()) << spec.name;
    EXPECT_EQ(spec.check(*spec.default_value), "") << spec.name;
    EXPECT_FALSE(spec.description.empty()) << spec.name;
    if (spec.type != pois::ParamType::boolean) {
      EXPECT_TRUE(spec.min && spec.max) << spec.name << " has no range";
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_refused(s, "dt", 0.0);
  expect_refused(s, "dt", -0.01);
  expect_refused(s, "dt", 1.0);
  expect_refused(s, "dt", nan);
  expect_accepted(s, "dt", 0.02);
  expect_refused(s, "velocity_iterations", std::int64_t{0});
  expect_refused(s, "position_iterations", std::int64_t{-3});
  expect_refused(s, "steps_per_env_step", std::int64_t{0});
  expect_refused(s, "steps_per_env_step", 2.0);  // wrong type
  expect_accepted(s, "steps_per_env_step", std::int64_t{4});
  expect_refused(s, "gravity", -9.81);
  expect_accepted(s, "gravity", 0.0);
}

}  // namespace

TEST(Box2dParams, CartPole) {
  const auto s = CartPole::schema();
  check_common(s);
  expect_refused(s, "cart_mass", 0.0);
  expect_refused(s, "cart_mass", -1.0);
  expect_refused(s, "pole_mass", 0.0);
  expect_refused(s, "pole_length", 0.0);
  expect_refused(s, "force_limit", 0.0);
  expect_refused(s, "angle_limit", 4.0);
  expect_refused(s, "x_limit", -2.4);
  expect_accepted(s, "cart_mass", 2.5);
}

TEST(Box2dParams, InvertedPendulum) {
  const auto s = InvertedPendulum::schema();
  check_common(s);
  expect_refused(s, "pole_mass", -0.1);
  expect_refused(s, "x_limit", 0.0);
  expect_refused(s, "termination_reward", 5.0);
}

TEST(Box2dParams, MountainCar) {
  const auto s = MountainCar::schema();
  check_common(s);
  expect_refused(s, "car_mass", 0.0);
  expect_refused(s, "track_friction", -0.1);
  expect_refused(s, "goal_x", 2.0);
  expect_refused(s, "force_limit", -1.0);
}

TEST(Box2dParams, Acrobot) {
  const auto s = Acrobot::schema();
  check_common(s);
  expect_refused(s, "link_length", 0.0);
  expect_refused(s, "link_mass", -0.5);
  expect_refused(s, "torque_limit", 0.0);
  const auto d = pois::Params::defaults(s);
  EXPECT_EQ(d.integer("velocity_iterations"), 20);
  EXPECT_EQ(d.integer("position_iterations"), 20);
  EXPECT_EQ(d.integer("steps_per_env_step"), 2);
  EXPECT_DOUBLE_EQ(d.real("dt"), 0.01);
}

TEST(Box2dParams, DoubleInvertedPendulum) {
  const auto s = DoubleInvertedPendulum::schema();
  check_common(s);
  expect_refused(s, "pole_length", 0.0);
  expect_refused(s, "joint_damping", -0.05);
  expect_refused(s, "x_limit", 0.0);
  expect_refused(s, "force_limit", 0.0);
}
