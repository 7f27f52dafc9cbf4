// Rewards and termination against hand-computed values. Zero gravity (a parameter) and
// zero action make the motion uniform, so the post-step state is known in closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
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
constexpr double tol = 1e-5;  // Box2D computes in float
}  // namespace

TEST(Box2dCartPoleReward, AliveRewardAtATiltedPole) {
  auto task = make<CartPole>({{"gravity", 0.0}});
  pois::Rng rng(1);
  double obs[4];
  task.set_state(CartPoleState{0.0, 0.0, 0.1, 0.0}, obs);
  const auto tr = task.step(zero_action, rng, obs);
  EXPECT_FALSE(tr.terminal);
  EXPECT_NEAR(tr.reward, 10.0 - (1.0 - std::cos(0.1)), tol);  // 9.995004165
}

TEST(Box2dCartPoleReward, ForceCostUsesTheClippedForce) {
  auto task = make<CartPole>({{"gravity", 0.0}});
  pois::Rng rng(1);
  double obs[4];
  task.set_state(CartPoleState{}, obs);
  const double big[1] = {3.0};  // clipped to 10 N
  const auto tr = task.step(big, rng, obs);
  EXPECT_FALSE(tr.terminal);
  EXPECT_NEAR(tr.reward, 10.0 - (1.0 - std::cos(obs[2])) - 1e-5 * 100.0, 1e-9);
  EXPECT_LT(tr.reward, 10.0 - 1e-3 + 1e-9);
  double obs_unit[4];
  auto twin = make<CartPole>({{"gravity", 0.0}});
  twin.set_state(CartPoleState{}, obs_unit);
  const double unit[1] = {1.0};
  EXPECT_EQ(twin.step(unit, rng, obs_unit).reward, tr.reward);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(obs_unit[i], obs[i]);
}

TEST(Box2dCartPoleReward, TerminatesPastTheTrackAndAngleLimits) {
  pois::Rng rng(1);
  double obs[4];
  auto task = make<CartPole>({{"gravity", 0.0}});
  task.set_state(CartPoleState{2.30, 1.0, 0.0, 0.0}, obs);  // x' = 2.35
  auto tr = task.step(zero_action, rng, obs);
  EXPECT_NEAR(obs[0], 2.35, tol);
  EXPECT_FALSE(tr.terminal);
  EXPECT_NEAR(tr.reward, 10.0, tol);
  task.set_state(CartPoleState{2.39, 1.0, 0.0, 0.0}, obs);  // x' = 2.44 > 2.4
  tr = task.step(zero_action, rng, obs);
  EXPECT_TRUE(tr.terminal);
  EXPECT_EQ(tr.reward, 0.0);
  task.set_state(CartPoleState{0.0, 0.0, -0.19, -0.4}, obs);  // theta' = -0.21
  tr = task.step(zero_action, rng, obs);
  EXPECT_NEAR(obs[2], -0.21, tol);
  EXPECT_TRUE(tr.terminal);
  EXPECT_EQ(tr.reward, 0.0);
}

TEST(Box2dCartPoleReward, NanActionEndsTheEpisodeWithNanReward) {
  auto task = make<CartPole>();
  pois::Rng rng(1);
  double obs[4];
  task.set_state(CartPoleState{}, obs);
  const double nan[1] = {std::numeric_limits<double>::quiet_NaN()};
  const auto tr = task.step(nan, rng, obs);
  EXPECT_TRUE(tr.terminal);
  EXPECT_TRUE(std::isnan(tr.reward));
  EXPECT_EQ(obs[0], 0.0);
}

TEST(Box2dInvertedPendulumReward, CosineOfTheWrappedAngle) {
  auto task = make<InvertedPendulum>({{"gravity", 0.0}});
  pois::Rng rng(1);
  double obs[4];
  task.set_state(CartPoleState{0.0, 0.0, 3.0, 0.5}, obs);  // theta' = 3.025
  const auto tr = task.step(zero_action, rng, obs);
  EXPECT_FALSE(tr.terminal);
  EXPECT_NEAR(tr.reward, std::cos(3.025), tol);
  EXPECT_NEAR(obs[2], 3.025, tol);
  task.set_state(CartPoleState{0.0, 0.0, 3.1, 1.0}, obs);  // 3.15 wraps to 3.15 - 2 pi
  task.step(zero_action, rng, obs);
  EXPECT_NEAR(obs[2], 3.15 - 2.0 * std::numbers::pi, 1e-4);  // the free cart recoils slightly
}

// rllab observes Box2D's accumulating body angle; `wrap_angle = false` reproduces it. Over
// two whole turns the raw angle passes 4 pi while the wrapped one stays in (-pi, pi], and
// the reward (a cosine) is the same either way.
TEST(Box2dInvertedPendulumReward, RawAngleAccumulatesWholeTurns) {
  auto raw = make<InvertedPendulum>({{"gravity", 0.0}, {"wrap_angle", false}});
  auto wrapped = make<InvertedPendulum>({{"gravity", 0.0}});
  pois::Rng rng(1);
  double obs_raw[4], obs_wrapped[4];
  const CartPoleState spinning{0.0, 0.0, 3.1, 20.0};  // the free cart takes some of the spin
  raw.set_state(spinning, obs_raw);
  wrapped.set_state(spinning, obs_wrapped);
  double largest = 0.0;
  for (int t = 0; t < 40; ++t) {
    const auto a = raw.step(zero_action, rng, obs_raw);
    const auto b = wrapped.step(zero_action, rng, obs_wrapped);
    EXPECT_NEAR(a.reward, b.reward, 1e-9);
    EXPECT_NEAR(std::remainder(obs_raw[2] - obs_wrapped[2], 2.0 * std::numbers::pi), 0.0, 1e-9);
    EXPECT_GT(obs_wrapped[2], -std::numbers::pi);
    EXPECT_LE(obs_wrapped[2], std::numbers::pi);
    largest = std::max(largest, obs_raw[2]);
  }
  EXPECT_GT(largest, 4.0 * std::numbers::pi);
}

TEST(Box2dInvertedPendulumReward, MinusHundredWhenTheCartLeaves) {
  auto task = make<InvertedPendulum>({{"gravity", 0.0}});
  pois::Rng rng(1);
  double obs[4];
  task.set_state(CartPoleState{-2.99, -1.0, std::numbers::pi, 0.0}, obs);  // x' = -3.04
  const auto tr = task.step(zero_action, rng, obs);
  EXPECT_TRUE(tr.terminal);
  EXPECT_EQ(tr.reward, -100.0);
}

TEST(Box2dMountainCarReward, HeightRewardAndGoal) {
  // In free flight above the track: y' = y + (v_y - g dt) dt (semi-implicit Euler).
  auto task = make<MountainCar>();
  pois::Rng rng(1);
  double obs[2];
  task.set_state(MountainCarState{0.3, 3.0, 0.0, 0.0, 0.0, 0.0}, obs);
  auto tr = task.step(zero_action, rng, obs);
  EXPECT_FALSE(tr.terminal);
  EXPECT_NEAR(tr.reward, -1.0 + 3.0 - 10.0 * 0.05 * 0.05, tol);          // 1.975
  task.set_state(MountainCarState{0.50, 3.0, 0.0, 1.0, 0.0, 0.0}, obs);  // x' = 0.55
  EXPECT_FALSE(task.step(zero_action, rng, obs).terminal);
  task.set_state(MountainCarState{0.58, 3.0, 0.0, 1.0, 0.0, 0.0}, obs);  // x' = 0.63 >= 0.6
  tr = task.step(zero_action, rng, obs);
  EXPECT_TRUE(tr.terminal);
  EXPECT_NEAR(tr.reward, 1.975, tol);
  task.set_state(MountainCarState{-1.97, 3.0, 0.0, -1.0, 0.0, 0.0}, obs);  // x' = -2.02
  EXPECT_TRUE(task.step(zero_action, rng, obs).terminal);
  task.set_state(MountainCarState{-1.90, 3.0, 0.0, -1.0, 0.0, 0.0}, obs);  // x' = -1.95
  EXPECT_FALSE(task.step(zero_action, rng, obs).terminal);
}

TEST(Box2dAcrobotReward, MinusTipDistanceToUprightTarget) {
  auto task = make<Acrobot>({{"gravity", 0.0}});
  pois::Rng rng(1);
  double obs[6];
  const double half_pi = std::numbers::pi / 2.0;
  task.set_state(AcrobotState{half_pi, half_pi, 0.0, 0.0}, obs);  // tip at (2, 0)
  auto tr = task.step(zero_action, rng, obs);
  EXPECT_FALSE(tr.terminal);
  EXPECT_NEAR(tr.reward, -std::sqrt(8.0), tol);
  task.set_state(AcrobotState{half_pi, 0.0, 0.0, 0.0}, obs);  // tip at (1, -1)
  tr = task.step(zero_action, rng, obs);
  EXPECT_NEAR(tr.reward, -std::sqrt(10.0), tol);
  task.set_state(AcrobotState{-half_pi, std::numbers::pi, 0.0, 0.0}, obs);  // tip at (-1, 1)
  tr = task.step(zero_action, rng, obs);
  EXPECT_NEAR(tr.reward, -std::sqrt(2.0), tol);
  EXPECT_NEAR(obs[0], -1.0, tol);  // sin th1
  EXPECT_NEAR(obs[4], -1.0, tol);  // cos th2
}

TEST(Box2dAcrobotReward, NeverTerminates) {
  auto task = make<Acrobot>();
  pois::Rng rng(1);
  double obs[6];
  task.reset(rng, obs);
  const double a_in[1] = {1.0};
  for (int t = 0; t < 500; ++t) ASSERT_FALSE(task.step(a_in, rng, obs).terminal);
}

TEST(Box2dDoubleInvertedPendulumReward, AliveBonusMinusDistanceAndVelocity) {
  auto task = make<DoubleInvertedPendulum>({{"gravity", 0.0}, {"joint_damping", 0.0}});
  pois::Rng rng(1);
  double obs[11];
  task.set_state(DoublePendulumState{}, obs);
  auto tr = task.step(zero_action, rng, obs);
  EXPECT_FALSE(tr.terminal);
  EXPECT_NEAR(tr.reward, 10.0 - 0.8 * 0.8, tol);  // tip at (0, 1.2)
  // Both poles tilted by 0.5 rad (q2 = 0): tip at 1.2 (sin 0.5, cos 0.5).
  task.set_state(DoublePendulumState{0.0, 0.5, 0.0, 0.0, 0.0, 0.0}, obs);
  tr = task.step(zero_action, rng, obs);
  const double x = 1.2 * std::sin(0.5), y = 1.2 * std::cos(0.5);
  EXPECT_FALSE(tr.terminal);
  EXPECT_NEAR(tr.reward, 10.0 - 0.01 * x * x - (y - 2.0) * (y - 2.0), 1e-4);
  EXPECT_NEAR(obs[1], std::sin(0.5), tol);
  EXPECT_NEAR(obs[3], std::cos(0.5), tol);
  // Tilted by 0.8 rad the tip is at 1.2 cos 0.8 = 0.836 <= 1: terminal.
  task.set_state(DoublePendulumState{0.0, 0.8, 0.0, 0.0, 0.0, 0.0}, obs);
  EXPECT_TRUE(task.step(zero_action, rng, obs).terminal);
}

TEST(Box2dDoubleInvertedPendulumReward, VelocityPenaltyAndClippedObservation) {
  // Upright, pole 2 spinning relative to pole 1 at 20 rad/s in zero gravity: the penalty
  // uses the raw hinge speed, the observation clips it to 10.
  auto task = make<DoubleInvertedPendulum>({{"gravity", 0.0}, {"joint_damping", 0.0}, {"dt", 0.0001}});
  pois::Rng rng(1);
  double obs[11];
  task.set_state(DoublePendulumState{0.0, 0.0, 0.0, 0.0, 0.0, 20.0}, obs);
  EXPECT_EQ(obs[7], 10.0);
  const auto tr = task.step(zero_action, rng, obs);
  // Over 0.2 ms nothing moves noticeably: 10 - (1.2 - 2)^2 - 5e-3 * 20^2.
  EXPECT_NEAR(tr.reward, 10.0 - 0.64 - 2.0, 0.02);
  EXPECT_EQ(obs[7], 10.0);
}
