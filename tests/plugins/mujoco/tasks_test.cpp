// The MuJoCo tasks' observations, rewards, terminations and resets against the
// definitions they follow (rllab's SwimmerEnv and InvertedDoublePendulumEnv, gym's v4
// locomotion tasks), recomputed here from mjData; determinism across lanes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include "inverted_double_pendulum.hpp"
#include "locomotion.hpp"
#include "mjcf_model.hpp"
#include "mujoco_test_helpers.hpp"
#include "pois/params.hpp"
#include "swimmer.hpp"

using namespace pois::mujoco_plugin;
using mujoco_test::make;

namespace {

const std::uint8_t on = 1;

template <class T>
struct Stepper {
  explicit Stepper(std::size_t lanes = 1)
      : env(make<T>(lanes)), obs(env->observation_space().dim() * lanes) {}
  void reset(std::uint64_t seed) {
    pois::Rng rng(seed);
    env->reset(0, rng, obs.data());
  }
  double step(std::vector<double> a) {
    double r = 0.0;
    pois::Rng rng(0);
    env->step(a.data(), &on, &rng, obs.data(), &r, &terminal);
    return r;
  }
  std::unique_ptr<MujocoEnvironment<T>> env;
  std::vector<double> obs;
  std::uint8_t terminal = 0;
};

}  // namespace

TEST(MujocoSwimmer, ObservationIsQposQvelAndTorsoCom) {
  Stepper<Swimmer> s;
  ASSERT_EQ(s.env->observation_space().dim(), 13u);
  ASSERT_EQ(s.env->action_space().dim(), 2u);
  s.reset(5);
  s.step({0.3, -0.7});
  const mjData& d = s.env->task(0).lane().data();
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.obs[i], d.qpos[i]);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.obs[5 + i], d.qvel[i]);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(s.obs[10 + i], d.subtree_com[3 + i]);
}

TEST(MujocoSwimmer, ControlIsFiftyTimesTheActionClipped) {
  Stepper<Swimmer> s;
  s.reset(1);
  s.step({0.3, -2.0});
  const mjData& d = s.env->task(0).lane().data();
  EXPECT_DOUBLE_EQ(d.ctrl[0], 15.0);
  EXPECT_EQ(d.ctrl[1], -50.0);
}

TEST(MujocoSwimmer, RewardIsComVelocityMinusControlCost) {
  Stepper<Swimmer> s;
  s.reset(3);
  for (int t = 0; t < 20; ++t) s.step({std::sin(0.4 * t), std::cos(0.4 * t)});
  const std::vector<double> a = {0.6, -0.25};
  // The centre of mass of the whole swimmer before and after: its mean velocity over the
  // step is close to the reward's instantaneous one at the end (50 ms step).
  const double x0 = s.obs[10];
  const double r = s.step(a);
  Swimmer& task = s.env->task(0);
  const mjModel& m = task.lane().model();
  const mjData& d = task.lane().data();
  // Independent recomputation: subtree momentum / subtree mass from each body's COM velocity.
  double momentum = 0.0, mass = 0.0;
  for (int b = 1; b < m.nbody; ++b) {
    mjtNum v[6];
    mj_objectVelocity(&m, &d, mjOBJ_BODY, b, v, 0);
    momentum += m.body_mass[b] * v[3];
    mass += m.body_mass[b];
  }
  const double cost = 0.005 * (0.6 * 0.6 + 0.25 * 0.25);
  EXPECT_NEAR(r, momentum / mass - cost, 1e-12);
  EXPECT_NEAR(momentum / mass, (s.obs[10] - x0) / 0.05, 0.05 + 0.5 * std::fabs(momentum / mass));
  EXPECT_FALSE(s.terminal);
}

TEST(MujocoSwimmer, ResetPerturbsQposAndQvel) {
  Stepper<Swimmer> s;
  double sq = 0.0, sv = 0.0;
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    s.reset(100 + k);
    for (int i = 0; i < 5; ++i) sq += s.obs[i] * s.obs[i], sv += s.obs[5 + i] * s.obs[5 + i];
  }
  EXPECT_NEAR(std::sqrt(sq / (5 * n)), 0.01, 0.001);
  EXPECT_NEAR(std::sqrt(sv / (5 * n)), 0.1, 0.01);
}

TEST(MujocoSwimmer, AtRestWithoutActionSwimsNowhere) {
  auto env = make<Swimmer>(1, {{"reset_qpos_std", 0.0}, {"reset_qvel_std", 0.0}});
  pois::Rng rng(4);
  std::vector<double> obs(13);
  env->reset(0, rng, obs.data());
  const double a[2] = {0.0, 0.0};
  double total = 0.0, r = 0.0;
  std::uint8_t terminal = 0;
  for (int t = 0; t < 100; ++t) {
    env->step(a, &on, &rng, obs.data(), &r, &terminal);
    total += r;
  }
  EXPECT_LT(std::fabs(total), 1e-9);
  EXPECT_LT(std::fabs(obs[0]), 1e-9);
}

TEST(MujocoInvertedDoublePendulum, ObservationRewardAndTermination) {
  Stepper<InvertedDoublePendulum> s;
  ASSERT_EQ(s.env->observation_space().dim(), 11u);
  s.reset(7);
  const double r = s.step({0.2});
  InvertedDoublePendulum& task = s.env->task(0);
  const mjData& d = task.lane().data();
  EXPECT_EQ(d.ctrl[0], 0.2);
  EXPECT_EQ(s.obs[0], d.qpos[0]);
  EXPECT_EQ(s.obs[1], std::sin(d.qpos[1]));
  EXPECT_EQ(s.obs[4], std::cos(d.qpos[2]));
  // The tip from the joint angles: pole 1 tilted by q1, pole 2 by q1 + q2, hinges about +y.
  const double q1 = d.qpos[1], q12 = d.qpos[1] + d.qpos[2];
  const double x = d.qpos[0] + 0.6 * std::sin(q1) + 0.6 * std::sin(q12),
               y = 0.6 * std::cos(q1) + 0.6 * std::cos(q12);
  EXPECT_NEAR(task.tip_x(), x, 1e-12);
  EXPECT_NEAR(task.tip_y(), y, 1e-12);
  const double v1 = d.qvel[1], v2 = d.qvel[2];
  EXPECT_NEAR(r, 10.0 - (0.01 * x * x + (y - 2) * (y - 2)) - (1e-3 * v1 * v1 + 5e-3 * v2 * v2), 1e-12);
  EXPECT_FALSE(s.terminal);
  int t = 0;
  while (!s.terminal && t < 500) s.step({0.0}), ++t;
  EXPECT_TRUE(s.terminal);  // unactuated, it falls
  EXPECT_LE(task.tip_y(), 1.0);
}

TEST(MujocoInvertedDoublePendulum, ResetTiltsPoleOneWithinTwentyDegrees) {
  Stepper<InvertedDoublePendulum> s;
  double lo = 1, hi = -1;
  for (int k = 0; k < 500; ++k) {
    s.reset(k);
    const mjData& d = s.env->task(0).lane().data();
    EXPECT_EQ(d.qpos[0], 0.0);
    EXPECT_EQ(d.qpos[2], 0.0);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(d.qvel[i], 0.0);
    lo = std::fmin(lo, d.qpos[1]), hi = std::fmax(hi, d.qpos[1]);
  }
  const double limit = 20.0 / 180.0 * std::numbers::pi;
  EXPECT_GE(lo, -limit);
  EXPECT_LE(hi, limit);
  EXPECT_LT(lo, -0.9 * limit);
  EXPECT_GT(hi, 0.9 * limit);
}

TEST(MujocoInvertedDoublePendulum, SliderLimitForceIsObserved) {
  Stepper<InvertedDoublePendulum> s;
  s.env->task(0).set_state(9.999, 0.0, 0.0, s.obs.data());
  s.step({1.0});  // 500 N into the limit at x = 10
  EXPECT_LT(s.obs[8], 0.0);
  EXPECT_EQ(s.obs[8], -10.0);  // clipped
}

TEST(MujocoHopper, GymObservationRewardAndHealth) {
  Stepper<Hopper> s;
  ASSERT_EQ(s.env->observation_space().dim(), 11u);
  ASSERT_EQ(s.env->action_space().dim(), 3u);
  s.reset(2);
  EXPECT_NEAR(s.obs[0], 1.25, 5e-3);  // qpos[1], the torso height
  Hopper& task = s.env->task(0);
  const double x0 = task.lane().data().qpos[0];
  const std::vector<double> a = {0.5, -0.4, 1.5};
  const double r = s.step(a);
  const mjData& d = task.lane().data();
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.obs[i], d.qpos[1 + i]);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(s.obs[5 + i], std::fmax(-10.0, std::fmin(10.0, d.qvel[i])));
  const double cost = 1e-3 * (0.25 + 0.16 + 1.0);
  EXPECT_NEAR(r, (d.qpos[0] - x0) / 0.008 + 1.0 - cost, 1e-12);
  // Falling over ends the episode: unhealthy once the torso is below 0.7 or tilted 0.2 rad.
  int t = 0;
  while (!s.terminal && t < 1000) s.step({1.0, 1.0, 1.0}), ++t;
  EXPECT_TRUE(s.terminal);
  EXPECT_FALSE(task.healthy());
}

TEST(MujocoWalker2d, EndsWhenTheTorsoDrops) {
  Stepper<Walker2d> s;
  ASSERT_EQ(s.env->observation_space().dim(), 17u);
  s.reset(2);
  int t = 0;
  while (!s.terminal && t < 1000) s.step({0, 0, 0, 0, 0, 0}), ++t;
  EXPECT_TRUE(s.terminal);
  const mjData& d = s.env->task(0).lane().data();
  EXPECT_TRUE(d.qpos[1] <= 0.8 || d.qpos[1] >= 2.0 || std::fabs(d.qpos[2]) >= 1.0);
}

TEST(MujocoHalfCheetah, NeverEndsAndChargesTenthOfControl) {
  Stepper<HalfCheetah> s;
  ASSERT_EQ(s.env->observation_space().dim(), 17u);
  s.reset(3);
  const double x0 = s.env->task(0).lane().data().qpos[0];
  const double r = s.step({1, 1, 1, 1, 1, 1});
  const mjData& d = s.env->task(0).lane().data();
  EXPECT_NEAR(r, (d.qpos[0] - x0) / 0.05 - 0.1 * 6.0, 1e-12);
  for (int t = 0; t < 300; ++t) s.step({std::sin(0.3 * t), 1, -1, 0.5, -0.5, 0});
  EXPECT_FALSE(s.terminal);
}

TEST(MujocoAnt, ObservesWithoutRootXY) {
  Stepper<Ant> s;
  ASSERT_EQ(s.env->observation_space().dim(), 27u);
  ASSERT_EQ(s.env->action_space().dim(), 8u);
  s.reset(4);
  EXPECT_NEAR(s.obs[0], 0.75, 0.1);  // qpos[2], the torso height
  const double r = s.step({0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(std::isfinite(r));
}

TEST(MujocoModel, AnyFileWithNamedBodies) {
  const std::string hopper = (shipped_model_directory() / "hopper.xml").string();
  auto env = make<MjcfModel>(1, {{"model", hopper},
                                 {"exclude_root_xy", true},
                                 {"ctrl_cost", 1e-3},
                                 {"alive_bonus", 1.0},
                                 {"frame_skip", std::int64_t{4}},
                                 {"height_body", std::string("torso")},
                                 {"height_range", std::vector<double>{0.7, 1e9}}});
  EXPECT_EQ(env->observation_space().dim(), 5u + 6u);  // rootx (the only root slide along x or y) left out
  EXPECT_EQ(env->action_space().dim(), 3u);
  pois::Rng rng(1);
  std::vector<double> obs(11);
  env->reset(0, rng, obs.data());
  const mjData& d = env->task(0).lane().data();
  const double x0 = d.xpos[3 * 1];
  double r = 0.0;
  std::uint8_t terminal = 0;
  const std::vector<double> a = {0.5, -1.0, 0.0};
  env->step(a.data(), &on, &rng, obs.data(), &r, &terminal);
  EXPECT_NEAR(r, (d.xpos[3] - x0) / 0.008 - 1e-3 * 1.25 + 1.0, 1e-12);
  EXPECT_EQ(obs[0], d.qpos[1]);
}

TEST(MujocoModel, RefusesMissingBodiesAndUnlimitedActuators) {
  const std::string swimmer = (shipped_model_directory() / "swimmer.xml").string();
  try {
    make<MjcfModel>(1, {{"model", swimmer}, {"forward_body", std::string("nose")}});
    FAIL() << "accepted a body the model lacks";
  } catch (const pois::ParamError& e) {
    const auto named = pois::ParamError::parse(e.what());
    ASSERT_TRUE(named);
    EXPECT_EQ(named->first, "forward_body");
    EXPECT_NE(std::string(e.what()).find("nose"), std::string::npos);
  }
}

// Lanes are independent copies: lane k of a 3-lane environment equals a 1-lane one fed the
// same generator, whatever the other lanes do.
template <class T>
void expect_lanes_independent(std::size_t action_dim) {
  auto single = make<T>(1);
  auto multi = make<T>(3);
  const std::size_t no = single->observation_space().dim();
  std::vector<double> o1(no), o3(3 * no);
  pois::Rng r1(11), r3a(11), r3b(12), r3c(13);
  single->reset(0, r1, o1.data());
  multi->reset(1, r3b, o3.data() + no);
  multi->reset(0, r3a, o3.data());
  multi->reset(2, r3c, o3.data() + 2 * no);
  std::vector<pois::Rng> rngs3 = {r3a, r3b, r3c};
  for (int t = 0; t < 60; ++t) {
    std::vector<double> a1(action_dim), a3(3 * action_dim);
    for (std::size_t i = 0; i < action_dim; ++i) {
      a1[i] = a3[i] = std::sin(0.3 * t + static_cast<double>(i));
      a3[action_dim + i] = -0.5;
      a3[2 * action_dim + i] = 0.9;
    }
    const std::uint8_t active3[3] = {1, static_cast<std::uint8_t>(t % 2), 1};
    double rw1, rw3[3] = {0, 0, 0};
    std::uint8_t te1, te3[3] = {0, 0, 0};
    single->step(a1.data(), &on, &r1, o1.data(), &rw1, &te1);
    multi->step(a3.data(), active3, rngs3.data(), o3.data(), rw3, te3);
    ASSERT_EQ(rw1, rw3[0]) << t;
    for (std::size_t i = 0; i < no; ++i) ASSERT_EQ(o1[i], o3[i]) << t;
    if (te1) break;
  }
}

TEST(MujocoDeterminism, LanesAreIndependent) {
  expect_lanes_independent<Swimmer>(2);
  expect_lanes_independent<InvertedDoublePendulum>(1);
  expect_lanes_independent<Hopper>(3);
  expect_lanes_independent<Walker2d>(6);
  expect_lanes_independent<HalfCheetah>(6);
  expect_lanes_independent<Ant>(8);
}

namespace {

// 200 steps of a_t,i = 0.9 sin(0.37 t + i); a terminal step starts a new episode from the
// same generator. Hashes every observation and reward.
template <class T>
std::uint64_t rollout_hash(std::uint64_t seed) {
  auto env = make<T>(1);
  const std::size_t na = env->action_space().dim();
  pois::Rng rng = pois::Rng::derive(seed, 0, 0, pois::Rng::environment);
  std::vector<double> obs(env->observation_space().dim()), a(na);
  mujoco_test::Hash h;
  env->reset(0, rng, obs.data());
  for (double o : obs) h.add(o);
  for (int t = 0; t < 200; ++t) {
    for (std::size_t i = 0; i < na; ++i) a[i] = 0.9 * std::sin(0.37 * t + static_cast<double>(i));
    double reward = 0.0;
    std::uint8_t terminal = 0;
    env->step(a.data(), &on, &rng, obs.data(), &reward, &terminal);
    for (double o : obs) h.add(o);
    h.add(reward);
    if (terminal) {
      env->reset(0, rng, obs.data());
      for (double o : obs) h.add(o);
    }
  }
  return h.h;
}

// The stored values were recorded with this code and Debian's libmujoco 2.2.2 on x86-64.
template <class T>
void check_hash(const char* name, std::uint64_t stored) {
  const std::uint64_t h = rollout_hash<T>(2018);
  std::printf("%s trajectory hash 0x%016llxULL\n", name, static_cast<unsigned long long>(h));
  EXPECT_EQ(h, stored) << name;
  EXPECT_EQ(rollout_hash<T>(2018), h) << name << ": a second run differs";
  EXPECT_NE(rollout_hash<T>(2019), h) << name << ": the seed has no effect";
}

}  // namespace

TEST(MujocoDeterminism, StoredTrajectories) {
  check_hash<Swimmer>("swimmer", 0xb5c8fbc9196b2bddULL);
  check_hash<InvertedDoublePendulum>("inverted-double-pendulum", 0x70d3ec40d95c1488ULL);
  check_hash<Hopper>("hopper", 0xa35cbbdcd77bc6f3ULL);
  check_hash<Walker2d>("walker2d", 0xb8c3a3c1f18df530ULL);
  check_hash<HalfCheetah>("half-cheetah", 0x068cd041c045e626ULL);
  check_hash<Ant>("ant", 0x20d4cd3b9fdeb12cULL);
}
