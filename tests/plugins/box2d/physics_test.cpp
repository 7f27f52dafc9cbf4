// Physical sanity of the Box2D tasks: equilibria, instability, Newton's law, energy.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "acrobot.hpp"
#include "cartpole.hpp"
#include "double_inverted_pendulum.hpp"
#include "inverted_pendulum.hpp"
#include "mountain_car.hpp"
#include "task_helpers.hpp"

using namespace pois::box2d_plugin;
using box2d_test::make;

namespace {
const double zero_action[1] = {0.0};
}

TEST(Box2dCartPole, UprightAtRestStaysUp) {
  auto task = make<CartPole>();
  pois::Rng rng(1);
  double obs[4];
  task.set_state(CartPoleState{}, obs);
  // Float rounding of the pole's centroid is the only disturbance; it grows like
  // exp(t sqrt(6 g / l)), so the pole stays up for seconds, not forever.
  for (int t = 0; t < 40; ++t) {  // 2 s
    const auto tr = task.step(zero_action, rng, obs);
    ASSERT_FALSE(tr.terminal) << "step " << t;
  }
  EXPECT_LT(std::abs(obs[2]), 1e-2);
  EXPECT_LT(std::abs(obs[0]), 1e-2);
}

TEST(Box2dCartPole, NudgedPoleFallsTheWayItLeans) {
  auto task = make<CartPole>();
  pois::Rng rng(1);
  double obs[4];
  task.set_state(CartPoleState{0.0, 0.0, 0.01, 0.0}, obs);
  int t = 0;
  for (; t < 100; ++t)
    if (task.step(zero_action, rng, obs).terminal) break;
  EXPECT_LT(t, 100) << "the pole should pass 0.2 rad within 5 s";
  EXPECT_GT(obs[2], 0.2);  // fell on the side it was nudged to
}

TEST(Box2dCartPole, ForceOnCartGivesRigidBodyAcceleration) {
  // Upright pole at rest, horizontal force F on the cart: with the hinge force H on the
  // pole, M a = F - H and H = m a / (1 + m l^2 / (4 I_c)), I_c = m (l^2 + w^2) / 12.
  auto task = make<CartPole>();
  pois::Rng rng(1);
  double obs[4];
  task.set_state(CartPoleState{}, obs);
  const double a_in[1] = {1.0};
  task.step(a_in, rng, obs);
  const double M = 1.0, m = 0.1, l = 1.0, w = CartPoleWorld::pole_width, F = 10.0, dt = 0.05;
  const double Ic = m * (l * l + w * w) / 12.0;
  const double expected = F / (M + m / (1.0 + m * l * l / (4.0 * Ic)));
  EXPECT_NEAR(obs[1] / dt, expected, 0.01 * expected);
  EXPECT_GT(std::abs(obs[1] / dt - F / (M + m)), 0.05 * F);  // the hinge is not rigid mass
}

TEST(Box2dCartPole, CartMassParameterChangesAcceleration) {
  auto task = make<CartPole>({{"cart_mass", 4.0}, {"pole_mass", 1e-4}});
  pois::Rng rng(1);
  double obs[4];
  task.set_state(CartPoleState{}, obs);
  const double a_in[1] = {0.8};
  task.step(a_in, rng, obs);
  EXPECT_NEAR(obs[1] / 0.05, 8.0 / 4.0, 1e-3);
}

TEST(Box2dInvertedPendulum, HangingAtRestStaysDown) {
  auto task = make<InvertedPendulum>();
  pois::Rng rng(1);
  double obs[4];
  task.set_state(CartPoleState{0.0, 0.0, std::numbers::pi, 0.0}, obs);
  for (int t = 0; t < 100; ++t) {
    const auto tr = task.step(zero_action, rng, obs);
    ASSERT_FALSE(tr.terminal);
    EXPECT_NEAR(tr.reward, -1.0, 1e-6);
  }
  EXPECT_NEAR(std::abs(obs[2]), std::numbers::pi, 1e-4);
}

TEST(Box2dMountainCar, FreeCarAcceleratesAtForceOverMass) {
  // Far above the track the car is in free flight: a = F/m along its own axis, plus g.
  auto task = make<MountainCar>();
  pois::Rng rng(1);
  double obs[2];
  const double angle = std::numbers::pi / 6.0;
  task.set_state(MountainCarState{0.0, 5.0, angle, 0.0, 0.0, 0.0}, obs);
  const double a_in[1] = {1.0};
  task.step(a_in, rng, obs);
  const double a = 1.0 / 0.4, dt = 0.05;
  EXPECT_NEAR(task.car_mass(), 0.4, 1e-6);
  EXPECT_NEAR(obs[1], std::cos(angle) * a * dt, 1e-5);
  EXPECT_NEAR(task.state().y_dot, (std::sin(angle) * a - 10.0) * dt, 1e-5);
}

TEST(Box2dMountainCar, FullForceFromRestCannotClimb) {
  auto task = make<MountainCar>();
  pois::Rng rng(1);
  double obs[2];
  task.set_state(MountainCarState{}, obs);
  const double a_in[1] = {1.0};
  double max_x = -10.0;
  for (int t = 0; t < 500; ++t) {
    const auto tr = task.step(a_in, rng, obs);
    ASSERT_FALSE(tr.terminal) << "reached x = " << obs[0] << " at step " << t;
    max_x = std::max(max_x, obs[0]);
  }
  EXPECT_GT(max_x, 0.05);  // it does move up the slope
  EXPECT_LT(max_x, 0.6);
}

TEST(Box2dMountainCar, RockingReachesTheGoal) {
  // Pushing along the velocity pumps energy in: the goal is reachable.
  auto task = make<MountainCar>();
  pois::Rng rng(1);
  double obs[2];
  task.set_state(MountainCarState{}, obs);
  double a_in[1] = {-1.0};
  bool reached = false;
  for (int t = 0; t < 500 && !reached; ++t) {
    if (std::abs(obs[1]) > 1e-3) a_in[0] = obs[1] > 0 ? 1.0 : -1.0;
    reached = task.step(a_in, rng, obs).terminal;
  }
  EXPECT_TRUE(reached);
  EXPECT_GE(obs[0], 0.6);
}

namespace {
double acrobot_energy(const Acrobot& task, double g) {
  double e = 0.0;
  for (const b2Body* b : {task.link1(), task.link2()}) {
    const double m = b->GetMass();
    const b2Vec2 c = b->GetLocalCenter();
    const double Ic = b->GetInertia() - m * b2Dot(c, c);
    const b2Vec2 v = b->GetLinearVelocity();
    const double w = b->GetAngularVelocity();
    e += 0.5 * m * (v.x * v.x + v.y * v.y) + 0.5 * Ic * w * w + m * g * b->GetWorldCenter().y;
  }
  return e;
}
}  // namespace

namespace {
// Energy drift of the unactuated acrobot released at (1, -0.5) rad over `seconds`.
double acrobot_energy_drift(double dt, std::int64_t steps_per_env_step, double seconds, double* max_speed) {
  auto task = make<Acrobot>({{"dt", dt}, {"steps_per_env_step", steps_per_env_step}});
  pois::Rng rng(1);
  double obs[6];
  task.set_state(AcrobotState{1.0, -0.5, 0.0, 0.0}, obs);
  const double e0 = acrobot_energy(task, 10.0);
  double drift = 0.0;
  *max_speed = 0.0;
  const int steps = static_cast<int>(std::lround(seconds / (dt * static_cast<double>(steps_per_env_step))));
  for (int t = 0; t < steps; ++t) {
    task.step(zero_action, rng, obs);
    drift = std::max(drift, std::abs(acrobot_energy(task, 10.0) - e0));
    *max_speed = std::max(*max_speed, std::abs(obs[2]));
  }
  return drift;
}
}  // namespace

TEST(Box2dAcrobot, UnactuatedEnergyIsNearlyConserved) {
  // Released at (1, -0.5) rad the motion holds 3.75 J above the hanging state. Box2D's
  // semi-implicit Euler loses energy at O(dt): small over 0.2 s at the task's dt, and
  // shrinking with dt.
  double speed = 0.0;
  EXPECT_LT(acrobot_energy_drift(0.01, 2, 0.2, &speed), 0.1);
  const double coarse = acrobot_energy_drift(0.01, 2, 1.0, &speed);
  EXPECT_GT(speed, 1.0);  // it really swung
  const double fine = acrobot_energy_drift(0.001, 20, 1.0, &speed);
  EXPECT_LT(fine, 0.15);
  EXPECT_LT(fine, coarse / 3.0);
}

TEST(Box2dAcrobot, HangingAtRestStaysDownAndTorqueTurnsTheElbow) {
  auto task = make<Acrobot>();
  pois::Rng rng(1);
  double obs[6];
  task.set_state(AcrobotState{}, obs);
  for (int t = 0; t < 50; ++t) task.step(zero_action, rng, obs);
  EXPECT_NEAR(obs[0], 0.0, 1e-5);
  EXPECT_NEAR(obs[3], 0.0, 1e-5);
  // A positive elbow torque turns link 2 counter-clockwise and link 1 the other way.
  task.set_state(AcrobotState{}, obs);
  const double a_in[1] = {0.2};
  task.step(a_in, rng, obs);
  EXPECT_GT(obs[5], 0.0);
  EXPECT_LT(obs[2], 0.0);
}

TEST(Box2dDoubleInvertedPendulum, MassesFollowMuJoCoCapsules) {
  auto task = make<DoubleInvertedPendulum>();
  EXPECT_NEAR(task.cart_mass(), 10.471975511965978, 1e-4);
  EXPECT_NEAR(task.pole_mass(), 4.198738581, 1e-4);
}

TEST(Box2dDoubleInvertedPendulum, UprightStaysUpNudgedFalls) {
  auto task = make<DoubleInvertedPendulum>();
  pois::Rng rng(1);
  double obs[11];
  task.set_state(DoublePendulumState{}, obs);
  for (int t = 0; t < 200; ++t) ASSERT_FALSE(task.step(zero_action, rng, obs).terminal);
  EXPECT_NEAR(task.tip().y, 1.2, 1e-4);
  task.set_state(DoublePendulumState{0.0, 0.05, 0.0, 0.0, 0.0, 0.0}, obs);
  int t = 0;
  for (; t < 300; ++t)
    if (task.step(zero_action, rng, obs).terminal) break;
  EXPECT_LT(t, 300);
  EXPECT_GT(obs[1], 0.0);  // q1 > 0: fell towards +x, MuJoCo's sign
  EXPECT_GT(task.tip().x, 0.0);
}

TEST(Box2dDoubleInvertedPendulum, SliderLimitStopsTheCartAndShowsItsForce) {
  auto task = make<DoubleInvertedPendulum>({{"x_limit", 0.5}, {"gravity", 0.0}});
  pois::Rng rng(1);
  double obs[11];
  task.set_state(DoublePendulumState{}, obs);
  const double a_in[1] = {0.2};  // 100 N towards +x
  bool pushed = false;
  for (int t = 0; t < 100; ++t) {
    task.step(a_in, rng, obs);
    pushed = pushed || obs[8] < -1.0;  // the limit pushes back
  }
  EXPECT_LE(obs[0], 0.5 + 0.01);
  EXPECT_TRUE(pushed);
}
