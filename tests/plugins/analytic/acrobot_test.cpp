#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "acrobot.hpp"

namespace pois::analytic_plugin {
namespace {

Acrobot make() {
  return Acrobot(Params::defaults(Acrobot::schema()));
}
constexpr double pi = std::numbers::pi;

TEST(Acrobot, HangingAtRestStaysAtRestAndPaysMinusOne) {
  auto task = make();
  task.set_state({0.0, 0.0, 0.0, 0.0});
  double obs[6];
  Rng rng(1);
  const double zero = 0.0;
  const Transition tr = task.step(&zero, rng, obs);
  const double expected[6] = {1.0, 0.0, 1.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(obs[i], expected[i]) << i;
  EXPECT_EQ(tr.reward, -1.0);
  EXPECT_FALSE(tr.terminal);
}

TEST(Acrobot, TipAboveTheLineIsTerminalWithRewardZero) {
  auto task = make();
  double obs[6];
  Rng rng(1);
  const double zero = 0.0;
  // Both links straight up: height -cos(pi) - cos(pi) = 2 > 1 (an equilibrium).
  task.set_state({pi, 0.0, 0.0, 0.0});
  Transition tr = task.step(&zero, rng, obs);
  EXPECT_TRUE(tr.terminal);
  EXPECT_EQ(tr.reward, 0.0);
  EXPECT_NEAR(obs[0], -1.0, 1e-9);
  // Link 1 horizontal, link 2 folded up: height 0 - cos(pi/2 + pi/2) = 1, not above it;
  // it starts to fall, so the step ends below the line.
  task.set_state({pi / 2, pi / 2, 0.0, 0.0});
  tr = task.step(&zero, rng, obs);
  EXPECT_FALSE(tr.terminal);
  EXPECT_EQ(tr.reward, -1.0);
}

TEST(Acrobot, UnactuatedEnergyIsConservedOverAFewSteps) {
  auto task = make();
  const Acrobot::State start{1.0, 0.5, 0.0, 0.0};
  task.set_state(start);
  const double e0 = task.energy(start);
  double obs[6];
  Rng rng(1);
  const double zero = 0.0;
  double largest_speed = 0.0;
  for (int t = 0; t < 5; ++t) {
    task.step(&zero, rng, obs);
    largest_speed = std::max(largest_speed, std::abs(obs[4]) + std::abs(obs[5]));
    // Energies are of order m g l ~ 10; RK4 at dt 0.2 keeps the drift well below 1e-2.
    EXPECT_NEAR(task.energy(task.state()), e0, 1e-2) << "step " << t;
  }
  EXPECT_GT(largest_speed, 0.5);  // it did move
}

TEST(Acrobot, TorqueDrivesTheSecondJointAndIsClipped) {
  auto a = make(), b = make();
  double oa[6], ob[6];
  Rng rng(1);
  const double one = 1.0, five = 5.0;
  a.set_state({0.0, 0.0, 0.0, 0.0});
  b.set_state({0.0, 0.0, 0.0, 0.0});
  a.step(&one, rng, oa);
  b.step(&five, rng, ob);
  EXPECT_GT(oa[5], 0.0);
  EXPECT_LT(oa[4], 0.0);  // reaction on link 1
  for (int i = 0; i < 6; ++i) EXPECT_EQ(oa[i], ob[i]);
}

TEST(Acrobot, VelocitiesAreClippedAndAnglesWrapped) {
  auto task = make();
  double obs[6];
  Rng rng(1);
  const double zero = 0.0;
  task.set_state({0.0, 0.0, 40.0, -40.0});  // both speeds still beyond the limits after 0.2 s
  task.step(&zero, rng, obs);
  const auto& s = task.state();
  EXPECT_EQ(std::abs(s[2]), 4 * pi);
  EXPECT_EQ(std::abs(s[3]), 9 * pi);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GE(s[i], -pi);
    EXPECT_LT(s[i], pi);
    EXPECT_NEAR(obs[2 * i], std::cos(s[i]), 1e-15);
    EXPECT_NEAR(obs[2 * i + 1], std::sin(s[i]), 1e-15);
  }
}

}  // namespace
}  // namespace pois::analytic_plugin
