// Properties every analytic task shares: determinism under the Rng, schema ranges, and
// the TaskEnvironment lane adapter.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "acrobot.hpp"
#include "cartpole_classic.hpp"
#include "lqg.hpp"
#include "mountain_car_continuous.hpp"

namespace pois::analytic_plugin {
namespace {

// Defaults, except a noisy two-dimensional LQG so its steps draw from the Rng too.
template <class T>
Params test_params() {
  Params p = Params::defaults(T::schema());
  if constexpr (std::is_same_v<T, Lqg>) {
    p.set("dimension", std::int64_t{2});
    p.set("a", std::vector<double>{0.9});
    p.set("noise_std", 0.1);
  }
  return p;
}

// Observations and rewards of one episode under actions that depend on the observation.
template <class T>
std::vector<double> trajectory(std::uint64_t seed, int steps = 50) {
  T task(test_params<T>());
  const std::size_t no = task.observation_space().dim(), na = task.action_space().dim();
  std::vector<double> obs(no), action(na), out;
  Rng rng(seed);
  task.reset(rng, obs.data());
  out.insert(out.end(), obs.begin(), obs.end());
  for (int t = 0; t < steps; ++t) {
    for (std::size_t i = 0; i < na; ++i) action[i] = std::sin(3.0 * t + obs[i % no]);
    const Transition tr = task.step(action.data(), rng, obs.data());
    out.insert(out.end(), obs.begin(), obs.end());
    out.push_back(tr.reward);
    if (tr.terminal) break;
  }
  return out;
}

template <class T>
class AnalyticTask : public ::testing::Test {};
using Tasks = ::testing::Types<Lqg, CartPoleClassic, MountainCarContinuous, Acrobot>;
TYPED_TEST_SUITE(AnalyticTask, Tasks);

TYPED_TEST(AnalyticTask, SameSeedSameTrajectoryDifferentSeedDifferent) {
  const auto a = trajectory<TypeParam>(42), b = trajectory<TypeParam>(42), c = trajectory<TypeParam>(43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  ASSERT_GT(a.size(), 10u);
}

TYPED_TEST(AnalyticTask, DefaultsSatisfyTheSchema) {
  const ParamSchema schema = TypeParam::schema();
  for (const ParamSpec& spec : schema.specs()) {
    ASSERT_TRUE(spec.default_value.has_value()) << spec.name;
    EXPECT_EQ(spec.check(*spec.default_value), "") << spec.name;
    EXPECT_FALSE(spec.description.empty()) << spec.name;
  }
}

TYPED_TEST(AnalyticTask, SpacesMatchWhatStepWrites) {
  TypeParam task(test_params<TypeParam>());
  std::vector<double> obs(task.observation_space().dim() + 1, 12345.0);
  Rng rng(1);
  task.reset(rng, obs.data());
  EXPECT_EQ(obs.back(), 12345.0);  // nothing written past the observation
  for (std::size_t i = 0; i + 1 < obs.size(); ++i) {
    EXPECT_GE(obs[i], task.observation_space().low[static_cast<Eigen::Index>(i)]);
    EXPECT_LE(obs[i], task.observation_space().high[static_cast<Eigen::Index>(i)]);
  }
}

std::string check(const ParamSchema& schema, const std::string& name, ParamValue v) {
  const ParamSpec* spec = schema.find(name);
  if (!spec) return "undeclared";
  return spec->check(v);
}

TEST(AnalyticSchemas, OutOfRangeValuesAreRefused) {
  const ParamSchema cp = CartPoleClassic::schema();
  EXPECT_NE(check(cp, "force_limit", 0.0), "");
  EXPECT_NE(check(cp, "dt", 0.0), "");
  EXPECT_NE(check(cp, "pole_mass", -0.1), "");
  EXPECT_NE(check(cp, "theta_limit_deg", 200.0), "");
  EXPECT_NE(check(cp, "force_limit", std::int64_t{10}), "");  // wrong type
  EXPECT_EQ(check(cp, "force_limit", 20.0), "");

  const ParamSchema mc = MountainCarContinuous::schema();
  EXPECT_NE(check(mc, "power", 0.0), "");
  EXPECT_NE(check(mc, "goal_position", 0.7), "");
  EXPECT_NE(check(mc, "goal_position", -0.4), "");  // the start region's right end
  EXPECT_NE(check(mc, "max_speed", -1.0), "");
  EXPECT_EQ(check(mc, "power", 0.003), "");

  const ParamSchema ac = Acrobot::schema();
  EXPECT_NE(check(ac, "dt", 1.5), "");
  EXPECT_NE(check(ac, "torque_limit", 0.0), "");
  EXPECT_NE(check(ac, "link_inertia", 0.0), "");
  EXPECT_EQ(check(ac, "torque_limit", 2.0), "");

  const ParamSchema lq = Lqg::schema();
  EXPECT_NE(check(lq, "dimension", std::int64_t{0}), "");
  EXPECT_NE(check(lq, "r", std::vector<double>{1.0, 0.0}), "");  // R must be positive definite
  EXPECT_NE(check(lq, "q", std::vector<double>{-1.0}), "");
  EXPECT_NE(check(lq, "a", std::vector<double>{}), "");
  EXPECT_NE(check(lq, "noise_std", -0.1), "");
  EXPECT_NE(check(lq, "init_distribution", std::string("cauchy")), "");
  EXPECT_EQ(check(lq, "init_distribution", std::string("gaussian")), "");
  EXPECT_EQ(check(lq, "r", std::vector<double>{1.0, 0.5}), "");
}

TEST(AnalyticSchemas, MountainCarGoalLeftOfTheStartIsRefused) {
  Params p = Params::defaults(MountainCarContinuous::schema());
  p.set("goal_position", -0.5);
  EXPECT_THROW(MountainCarContinuous task(p), std::invalid_argument);
}

// Lanes are independent copies: an inactive lane is neither stepped nor written, and each
// active lane evolves exactly as a lone task fed the same actions and Rng.
TEST(TaskEnvironmentAdapter, StepsLanesIndependently) {
  const Params params = test_params<Lqg>();  // noisy: each lane's Rng matters in steps
  Context context;
  context.lanes = 3;
  TaskEnvironment<Lqg> env(params, context);
  ASSERT_EQ(env.lanes(), 3u);
  const std::size_t n = env.observation_space().dim();
  ASSERT_EQ(n, 2u);

  std::vector<Lqg> lone;
  std::vector<Rng> lone_rngs, rngs;
  std::vector<double> obs(3 * n), lone_obs(3 * n);
  for (std::size_t k = 0; k < 3; ++k) {
    lone.emplace_back(params);
    rngs.emplace_back(100 + k);
    lone_rngs.emplace_back(100 + k);
    env.reset(k, rngs[k], obs.data() + k * n);
    lone[k].reset(lone_rngs[k], lone_obs.data() + k * n);
  }
  EXPECT_EQ(obs, lone_obs);

  const std::vector<double> actions = {0.1, -0.2, 5.0, 5.0, -0.3, 0.4};
  const std::vector<std::uint8_t> some = {1, 0, 1}, all = {1, 1, 1};
  std::vector<double> rewards(3, -7.0);
  std::vector<std::uint8_t> terminals(3, 9);
  const std::vector<double> lane1_before(obs.begin() + n, obs.begin() + 2 * n);
  env.step(actions.data(), some.data(), rngs.data(), obs.data(), rewards.data(), terminals.data());
  EXPECT_EQ(std::vector<double>(obs.begin() + n, obs.begin() + 2 * n), lane1_before);
  EXPECT_EQ(env.task(1).state(), lane1_before);
  EXPECT_EQ(rewards[1], -7.0);
  EXPECT_EQ(terminals[1], 9);
  for (std::size_t k : {0u, 2u}) {
    const Transition tr = lone[k].step(actions.data() + k * n, lone_rngs[k], lone_obs.data() + k * n);
    EXPECT_EQ(rewards[k], tr.reward);
    EXPECT_EQ(terminals[k], 0);
  }
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (i < n || i >= 2 * n) {
      EXPECT_EQ(obs[i], lone_obs[i]) << i;
    }
  }

  // Now lane 1 takes its first step, with the action it gets now.
  env.step(actions.data(), all.data(), rngs.data(), obs.data(), rewards.data(), terminals.data());
  for (std::size_t k = 0; k < 3; ++k) {
    const Transition tr = lone[k].step(actions.data() + k * n, lone_rngs[k], lone_obs.data() + k * n);
    EXPECT_EQ(rewards[k], tr.reward) << k;
  }
  EXPECT_EQ(obs, lone_obs);
  // The lanes really are different episodes.
  EXPECT_NE(obs[0], obs[n]);
}

TEST(TaskEnvironmentAdapter, ReportsTerminalsPerLane) {
  Context context;
  context.lanes = 2;
  TaskEnvironment<CartPoleClassic> env(Params::defaults(CartPoleClassic::schema()), context);
  env.task(0).set_state({2.39, 1.0, 0.0, 0.0});  // leaves the track this step
  env.task(1).set_state({0.0, 0.0, 0.0, 0.0});
  std::vector<Rng> rngs = {Rng(1), Rng(2)};
  const double actions[2] = {0.0, 0.0};
  const std::uint8_t active[2] = {1, 1};
  double obs[8], rewards[2];
  std::uint8_t terminals[2];
  env.step(actions, active, rngs.data(), obs, rewards, terminals);
  EXPECT_EQ(terminals[0], 1);
  EXPECT_EQ(terminals[1], 0);
  EXPECT_EQ(rewards[0], 1.0);
  EXPECT_EQ(rewards[1], 1.0);
}

}  // namespace
}  // namespace pois::analytic_plugin
