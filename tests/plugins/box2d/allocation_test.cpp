// step() must not allocate: this executable replaces malloc, calloc and realloc (glibc
// lets the main program interpose them; Box2D's b2Alloc and operator new both land here)
// and counts the calls made while the tasks step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "acrobot.hpp"
#include "cartpole.hpp"
#include "double_inverted_pendulum.hpp"
#include "inverted_pendulum.hpp"
#include "mountain_car.hpp"
#include "pois/environment.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
}

namespace {
bool counting = false;
long allocations = 0;
}  // namespace

extern "C" void* malloc(std::size_t n) {
  if (counting) ++allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t m) {
  if (counting) ++allocations;
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (counting) ++allocations;
  return __libc_realloc(p, n);
}

using namespace pois::box2d;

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
    allocations = 0;
    counting = true;
    env.step(&a, &active, &rng, obs.data(), &reward, &terminal);
    counting = false;
    total += allocations;
    if (terminal) env.reset(0, rng, obs.data());
  }
  return total;
}

}  // namespace

TEST(Box2dAllocation, CounterSeesAllocations) {
  counting = true;
  allocations = 0;
  auto* v = new std::vector<double>(100);
  counting = false;
  EXPECT_GE(allocations, 1);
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
