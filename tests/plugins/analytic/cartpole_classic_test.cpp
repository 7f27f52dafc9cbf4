#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cartpole_classic.hpp"

namespace pois::analytic_plugin {
namespace {

CartPoleClassic make() {
  return CartPoleClassic(Params::defaults(CartPoleClassic::schema()));
}

TEST(CartPoleClassic, OneEulerStepMatchesHandComputation) {
  auto task = make();
  task.set_state({0.01, 0.02, 0.03, 0.04});
  const double action = 0.5;  // force 5 N
  double obs[4];
  Rng rng(1);
  const Transition tr = task.step(&action, rng, obs);
  // temp = (F + m_p l thd^2 sin th) / M; th_acc = (g sin th - cos th temp) / (l (4/3 - m_p cos^2 th / M));
  // x_acc = temp - m_p l th_acc cos th / M, with F = 5, M = 1.1, m_p l = 0.05, l = 0.5:
  // x_acc = 4.856232126748454, th_acc = -6.840136626299817; Euler with dt 0.02, positions
  // advanced with the old velocities.
  EXPECT_NEAR(obs[0], 0.01 + 0.02 * 0.02, 1e-15);
  EXPECT_NEAR(obs[1], 0.02 + 0.02 * 4.856232126748454, 1e-13);
  EXPECT_NEAR(obs[2], 0.03 + 0.02 * 0.04, 1e-15);
  EXPECT_NEAR(obs[3], 0.04 - 0.02 * 6.840136626299817, 1e-13);
  EXPECT_EQ(tr.reward, 1.0);
  EXPECT_FALSE(tr.terminal);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(obs[i], task.state()[i]);
}

TEST(CartPoleClassic, ActionIsClippedToTheForceLimit) {
  auto a = make(), b = make();
  a.set_state({0.0, 0.0, 0.0, 0.0});
  b.set_state({0.0, 0.0, 0.0, 0.0});
  double oa[4], ob[4];
  Rng rng(1);
  const double big = 7.0, one = 1.0;
  a.step(&big, rng, oa);
  b.step(&one, rng, ob);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(oa[i], ob[i]);
  // From rest upright: x_acc = F / M - m_p l th_acc / M with th_acc = -F / M / (l (4/3 - m_p / M)).
  const double M = 1.1, F = 10.0, th_acc = -(F / M) / (0.5 * (4.0 / 3.0 - 0.1 / M));
  EXPECT_NEAR(ob[1], 0.02 * (F / M - 0.05 * th_acc / M), 1e-14);
  EXPECT_NEAR(ob[3], 0.02 * th_acc, 1e-14);
}

TEST(CartPoleClassic, TerminatesOnPositionAndAngleAndPaysTheTerminatingStep) {
  auto task = make();
  double obs[4];
  Rng rng(1);
  const double zero = 0.0;
  struct Case {
    CartPoleClassic::State state;
    bool terminal;
  };
  const double limit = 12.0 * std::numbers::pi / 180.0;  // 0.20943951...
  const Case cases[] = {
      {{2.39, 0.0, 0.0, 0.0}, false},           // x' = 2.39
      {{2.39, 1.0, 0.0, 0.0}, true},            // x' = 2.41 > 2.4
      {{-2.39, -1.0, 0.0, 0.0}, true},          // x' = -2.41
      {{0.0, 0.0, limit - 0.003, 0.1}, false},  // theta' = limit - 0.001
      {{0.0, 0.0, limit - 0.001, 0.1}, true},   // theta' = limit + 0.001
      {{0.0, 0.0, -limit + 0.001, -0.1}, true},
  };
  for (const Case& c : cases) {
    task.set_state(c.state);
    const Transition tr = task.step(&zero, rng, obs);
    EXPECT_EQ(tr.terminal, c.terminal) << "x = " << c.state[0] << ", theta = " << c.state[2];
    EXPECT_EQ(tr.reward, 1.0);
  }
}

TEST(CartPoleClassic, NanActionEndsTheEpisode) {
  auto task = make();
  task.set_state({0.0, 0.0, 0.0, 0.0});
  double obs[4];
  Rng rng(1);
  const double nan = std::nan("");
  EXPECT_TRUE(task.step(&nan, rng, obs).terminal);
}

// Without control the pole falls within the horizon; a linear controller (the kind the
// framework learns) balances it for all 500 steps, capping the return at 500.
TEST(CartPoleClassic, UncontrolledFallsAndLinearControllerReachesTheCap) {
  auto run = [](bool controlled, std::uint64_t seed) {
    auto task = make();
    Rng rng(seed);
    double obs[4];
    task.reset(rng, obs);
    double total = 0.0;
    for (int t = 0; t < 500; ++t) {
      const double a = controlled ? 0.1 * obs[0] + 0.3 * obs[1] + 3.0 * obs[2] + 0.5 * obs[3] : 0.0;
      const Transition tr = task.step(&a, rng, obs);
      total += tr.reward;
      if (tr.terminal) break;
    }
    return total;
  };
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    EXPECT_LT(run(false, seed), 200.0) << "seed " << seed;
    EXPECT_EQ(run(true, seed), 500.0) << "seed " << seed;
  }
}

TEST(CartPoleClassic, InitialStateIsWithinInitRange) {
  auto task = make();
  Rng rng(3);
  double obs[4];
  double largest = 0.0;
  for (int e = 0; e < 200; ++e) {
    task.reset(rng, obs);
    for (double v : obs) {
      EXPECT_LE(std::abs(v), 0.05);
      largest = std::max(largest, std::abs(v));
    }
  }
  EXPECT_GT(largest, 0.045);  // the draws do fill the range
}

}  // namespace
}  // namespace pois::analytic_plugin
