// step() and reset() must not allocate: the test allocation counter (tests/support)
// replaces the malloc family in this executable; Box2D's b2Alloc and operator new both land
// there.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "acrobot.hpp"
#include "allocation_counter.hpp"
#include "cartpole.hpp"
#include "double_inverted_pendulum.hpp"
#include "inverted_pendulum.hpp"
#include "mountain_car.hpp"
#include "pois/environment.hpp"

using namespace pois::box2d_plugin;

namespace {

// Steps 400 times with a swinging action, resetting (uncounted) after terminal steps.
template <class T>
long allocations_while_stepping() {
  pois::TaskEnvironment<T> env(pois::Params::defaults(T::schema()), pois::Context{});
  pois::Rng rng(3);
  std::vector<double> obs(env.observation_space().dim());
  env.reset(0, rng, obs.data());
  const std::uint8_t active = 1;
  long total = 0;
  for (int t = 0; t < 400; ++t) {
    const double a = std::sin(0.05 * t);
    double reward;
    std::uint8_t terminal;
    total += pois::testing::count_allocations(
        [&] { env.step(&a, &active, &rng, obs.data(), &reward, &terminal); });
    if (terminal) env.reset(0, rng, obs.data());
  }
  return total;
}

// Every reset builds a fresh world; after two warm-up resets its memory is the arena's
// (plugins/box2d/world_memory.hpp), so 20 more resets, each after a few steps, allocate
// nothing.
template <class T>
long allocations_while_resetting() {
  pois::TaskEnvironment<T> env(pois::Params::defaults(T::schema()), pois::Context{});
  pois::Rng rng(5);
  std::vector<double> obs(env.observation_space().dim());
  const std::uint8_t active = 1;
  const double a = 0.3;
  double reward;
  std::uint8_t terminal;
  for (int k = 0; k < 2; ++k) env.reset(0, rng, obs.data());
  long total = 0;
  for (int k = 0; k < 20; ++k) {
    total += pois::testing::count_allocations([&] { env.reset(0, rng, obs.data()); });
    for (int t = 0; t < 5; ++t) env.step(&a, &active, &rng, obs.data(), &reward, &terminal);
  }
  return total;
}

}  // namespace

TEST(Box2dAllocation, ResetDoesNotAllocate) {
  EXPECT_EQ(allocations_while_resetting<CartPole>(), 0);
  EXPECT_EQ(allocations_while_resetting<InvertedPendulum>(), 0);
  EXPECT_EQ(allocations_while_resetting<MountainCar>(), 0);
  EXPECT_EQ(allocations_while_resetting<Acrobot>(), 0);
  EXPECT_EQ(allocations_while_resetting<DoubleInvertedPendulum>(), 0);
}

TEST(Box2dAllocation, CounterSeesAllocations) {
  std::vector<double>* v = nullptr;
  EXPECT_GE(pois::testing::count_allocations([&] { v = new std::vector<double>(100); }), 1);
  delete v;
}

TEST(Box2dAllocation, CartPoleStepDoesNotAllocate) {
  EXPECT_EQ(allocations_while_stepping<CartPole>(), 0);
}
TEST(Box2dAllocation, InvertedPendulumStepDoesNotAllocate) {
  EXPECT_EQ(allocations_while_stepping<InvertedPendulum>(), 0);
}
TEST(Box2dAllocation, MountainCarStepDoesNotAllocate) {
  EXPECT_EQ(allocations_while_stepping<MountainCar>(), 0);
}
TEST(Box2dAllocation, AcrobotStepDoesNotAllocate) {
  EXPECT_EQ(allocations_while_stepping<Acrobot>(), 0);
}
TEST(Box2dAllocation, DoubleInvertedPendulumStepDoesNotAllocate) {
  EXPECT_EQ(allocations_while_stepping<DoubleInvertedPendulum>(), 0);
}
