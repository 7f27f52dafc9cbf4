#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mountain_car_continuous.hpp"

namespace pois::analytic_plugin {
namespace {

MountainCarContinuous make() {
  return MountainCarContinuous(Params::defaults(MountainCarContinuous::schema()));
}

TEST(MountainCarContinuous, OneStepMatchesHandComputation) {
  auto task = make();
  task.set_state({-0.5, 0.0});
  double obs[2];
  Rng rng(1);
  const double a = 1.0;
  const Transition tr = task.step(&a, rng, obs);
  // v' = 0 + 0.0015 - 0.0025 cos(-1.5) = 0.0013231569958307428; x' = -0.5 + v'.
  EXPECT_NEAR(obs[1], 0.0013231569958307428, 1e-17);
  EXPECT_NEAR(obs[0], -0.49867684300416926, 1e-16);
  EXPECT_NEAR(tr.reward, -0.1, 1e-15);
  EXPECT_FALSE(tr.terminal);
}

TEST(MountainCarContinuous, GoalPaysHundredMinusTheClippedActionCost) {
  auto task = make();
  double obs[2];
  Rng rng(1);
  const double zero = 0.0, half = 0.5, three = 3.0;
  task.set_state({0.44, 0.05});  // v' = 0.05 - 0.0025 cos(1.32) ~ 0.0494, x' ~ 0.489 >= 0.45
  Transition tr = task.step(&zero, rng, obs);
  EXPECT_TRUE(tr.terminal);
  EXPECT_DOUBLE_EQ(tr.reward, 100.0);
  task.set_state({0.44, 0.05});
  tr = task.step(&half, rng, obs);
  EXPECT_TRUE(tr.terminal);
  EXPECT_DOUBLE_EQ(tr.reward, 100.0 - 0.1 * 0.25);
  task.set_state({0.0, 0.01});  // x' ~ 0.0075: not at the goal
  tr = task.step(&three, rng, obs);
  EXPECT_FALSE(tr.terminal);
  EXPECT_DOUBLE_EQ(tr.reward, -0.1);  // cost of the clipped action 1, not of 3
}

TEST(MountainCarContinuous, VelocityAndPositionClipping) {
  auto task = make();
  double obs[2];
  Rng rng(1);
  const double one = 1.0, minus_one = -1.0;
  task.set_state({-0.6, 0.069});  // v + 0.0015 - 0.0025 cos(-1.8) = 0.0711 > 0.07
  task.step(&one, rng, obs);
  EXPECT_EQ(obs[1], 0.07);
  EXPECT_NEAR(obs[0], -0.53, 1e-15);
  task.set_state({-1.19, -0.05});  // hits the left wall: stops there
  task.step(&minus_one, rng, obs);
  EXPECT_EQ(obs[0], MountainCarContinuous::min_position);
  EXPECT_EQ(obs[1], 0.0);
}

// Gravity (0.0025) beats the engine (0.0015) on the slope: full force from the valley
// floor gets stuck; rocking (push along the velocity) reaches the goal. The second half
// shows the first half can fail.
TEST(MountainCarContinuous, FullForceFromRestCannotClimbButRockingCan) {
  auto run = [](bool rocking) {
    auto task = make();
    task.set_state({-0.5, 0.0});
    double obs[2] = {-0.5, 0.0};
    Rng rng(1);
    double highest = -1.2;
    for (int t = 0; t < 200; ++t) {
      const double a = rocking ? (obs[1] >= 0.0 ? 1.0 : -1.0) : 1.0;
      const Transition tr = task.step(&a, rng, obs);
      highest = std::max(highest, obs[0]);
      if (tr.terminal) return std::make_pair(true, highest);
    }
    return std::make_pair(false, highest);
  };
  const auto [straight_reached, straight_highest] = run(false);
  EXPECT_FALSE(straight_reached);
  EXPECT_LT(straight_highest, 0.0);
  const auto [rocking_reached, rocking_highest] = run(true);
  EXPECT_TRUE(rocking_reached);
  EXPECT_GE(rocking_highest, 0.45);
}

TEST(MountainCarContinuous, StartsInTheValleyAtRest) {
  auto task = make();
  Rng rng(5);
  double obs[2];
  for (int e = 0; e < 100; ++e) {
    task.reset(rng, obs);
    EXPECT_GE(obs[0], -0.6);
    EXPECT_LT(obs[0], -0.4);
    EXPECT_EQ(obs[1], 0.0);
  }
}

}  // namespace
}  // namespace pois::analytic_plugin
