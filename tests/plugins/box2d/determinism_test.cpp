// Seeded rollouts through pois::TaskEnvironment (the code the plugin runs) reproduce a
// stored trajectory hash bit for bit; episodes do not depend on what ran before.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "acrobot.hpp"
#include "cartpole.hpp"
#include "double_inverted_pendulum.hpp"
#include "inverted_pendulum.hpp"
#include "mountain_car.hpp"
#include "pois/environment.hpp"
#include "task_helpers.hpp"

using namespace pois::box2d_plugin;

namespace {

// 300 steps with the fixed action sequence a_t = 0.9 sin(0.37 t); a terminal step starts a
// new episode from the same generator. Hashes every observation and reward. The stored
// values were recorded with this code on x86-64 (SSE2 float, no FMA contraction).
template <class T>
std::uint64_t rollout_hash(std::uint64_t seed, int steps = 300) {
  pois::TaskEnvironment<T> env(pois::Params::defaults(T::schema()), pois::Context{});
  pois::Rng rng = pois::Rng::derive(seed, 0, 0, pois::Rng::environment);
  std::vector<double> obs(env.observation_space().dim());
  box2d_test::Hash h;
  env.reset(0, rng, obs.data());
  for (double o : obs) h.add(o);
  const std::uint8_t active = 1;
  for (int t = 0; t < steps; ++t) {
    const double a = 0.9 * std::sin(0.37 * t);
    double reward = 0.0;
    std::uint8_t terminal = 0;
    env.step(&a, &active, &rng, obs.data(), &reward, &terminal);
    for (double o : obs) h.add(o);
    h.add(reward);
    if (terminal) {
      env.reset(0, rng, obs.data());
      for (double o : obs) h.add(o);
    }
  }
  return h.h;
}

template <class T>
void check_task(const char* name, std::uint64_t stored) {
  const std::uint64_t h = rollout_hash<T>(2018);
  std::printf("%s trajectory hash 0x%016llxULL\n", name, static_cast<unsigned long long>(h));
  EXPECT_EQ(h, stored) << name;
  EXPECT_EQ(rollout_hash<T>(2018), h) << name << ": a second run differs";
  EXPECT_NE(rollout_hash<T>(2019), h) << name << ": the seed has no effect";
}

}  // namespace

TEST(Box2dDeterminism, CartPole) {
  check_task<CartPole>("cartpole", 0x4d9732a2689d12e4ULL);
}
TEST(Box2dDeterminism, InvertedPendulum) {
  check_task<InvertedPendulum>("inverted-pendulum", 0x2c081794150f4002ULL);
}
TEST(Box2dDeterminism, MountainCar) {
  check_task<MountainCar>("mountain-car", 0xee68fa67cd17fb87ULL);
}
TEST(Box2dDeterminism, Acrobot) {
  check_task<Acrobot>("acrobot", 0xe06cccfd0b9a659eULL);
}
TEST(Box2dDeterminism, DoubleInvertedPendulum) {
  check_task<DoubleInvertedPendulum>("double-inverted-pendulum", 0x0ffacc52d6a8f487ULL);
}

TEST(Box2dDeterminism, EpisodeDoesNotDependOnThePreviousOne) {
  // A fresh world per episode: the same episode seed gives the same episode whether or
  // not the instance ran another episode before.
  auto fresh = box2d_test::make<MountainCar>();
  auto used = box2d_test::make<MountainCar>();
  double o1[2], o2[2];
  pois::Rng warm(7);
  used.reset(warm, o2);
  const double push[1] = {1.0};
  for (int t = 0; t < 40; ++t) used.step(push, warm, o2);
  pois::Rng r1(99), r2(99);
  fresh.reset(r1, o1);
  used.reset(r2, o2);
  for (int t = 0; t < 100; ++t) {
    const double a[1] = {std::cos(0.2 * t)};
    const auto t1 = fresh.step(a, r1, o1);
    const auto t2 = used.step(a, r2, o2);
    ASSERT_EQ(t1.reward, t2.reward) << "step " << t;
    ASSERT_EQ(o1[0], o2[0]);
    ASSERT_EQ(o1[1], o2[1]);
  }
}

TEST(Box2dDeterminism, LanesAreIndependent) {
  // Two lanes stepped together equal each lane run alone.
  pois::Context ctx;
  ctx.lanes = 2;
  pois::TaskEnvironment<CartPole> env(pois::Params::defaults(CartPole::schema()), ctx);
  pois::TaskEnvironment<CartPole> solo(pois::Params::defaults(CartPole::schema()), pois::Context{});
  pois::Rng rngs[2] = {pois::Rng(5), pois::Rng(6)};
  pois::Rng solo_rng(6);
  double obs[8], solo_obs[4], rewards[2], solo_reward;
  std::uint8_t active[2] = {1, 1}, terminals[2], solo_terminal;
  env.reset(0, rngs[0], obs);
  env.reset(1, rngs[1], obs + 4);
  solo.reset(0, solo_rng, solo_obs);
  for (int t = 0; t < 50; ++t) {
    const double actions[2] = {0.3, -0.2};
    const double solo_action = -0.2;
    env.step(actions, active, rngs, obs, rewards, terminals);
    solo.step(&solo_action, active, &solo_rng, solo_obs, &solo_reward, &solo_terminal);
    for (int i = 0; i < 4; ++i) ASSERT_EQ(obs[4 + i], solo_obs[i]);
    ASSERT_EQ(rewards[1], solo_reward);
    if (terminals[1]) break;
  }
}
