// step() must not allocate: the test allocation counter (tests/support) replaces the
// malloc family in this executable; MuJoCo's mju_malloc and operator new both land there.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "allocation_counter.hpp"
#include "inverted_double_pendulum.hpp"
#include "locomotion.hpp"
#include "mjcf_model.hpp"
#include "mujoco_test_helpers.hpp"
#include "swimmer.hpp"

using namespace pois::mujoco_plugin;

namespace {

// Two lanes step 300 times with swinging actions, resetting (uncounted) after terminal steps.
template <class T>
long allocations_while_stepping(std::vector<std::pair<std::string, pois::ParamValue>> overrides = {}) {
  auto env = mujoco_test::make<T>(2, std::move(overrides));
  const std::size_t na = env->action_space().dim(), no = env->observation_space().dim();
  std::vector<pois::Rng> rngs = {pois::Rng(3), pois::Rng(4)};
  std::vector<double> obs(2 * no), a(2 * na), rewards(2);
  for (std::size_t k = 0; k < 2; ++k) env->reset(k, rngs[k], obs.data() + k * no);
  const std::uint8_t active[2] = {1, 1};
  std::uint8_t terminal[2] = {0, 0};
  long total = 0;
  for (int t = 0; t < 300; ++t) {
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = std::sin(0.05 * t + static_cast<double>(i));
    total += pois::testing::count_allocations(
        [&] { env->step(a.data(), active, rngs.data(), obs.data(), rewards.data(), terminal); });
    for (std::size_t k = 0; k < 2; ++k)
      if (terminal[k]) env->reset(k, rngs[k], obs.data() + k * no);
  }
  return total;
}

}  // namespace

TEST(MujocoAllocation, CounterSeesMujocoAllocations) {
  mjModel* m = nullptr;
  EXPECT_GE(pois::testing::count_allocations([&] {
              m = mj_loadXML((shipped_model_directory() / "swimmer.xml").c_str(), nullptr, nullptr, 0);
            }),
            1);
  ASSERT_NE(m, nullptr);
  mj_deleteModel(m);
}

TEST(MujocoAllocation, SwimmerStepDoesNotAllocate) {
  EXPECT_EQ(allocations_while_stepping<Swimmer>(), 0);
}
TEST(MujocoAllocation, InvertedDoublePendulumStepDoesNotAllocate) {
  EXPECT_EQ(allocations_while_stepping<InvertedDoublePendulum>(), 0);
}
TEST(MujocoAllocation, HopperStepDoesNotAllocate) {
  EXPECT_EQ(allocations_while_stepping<Hopper>(), 0);
}
TEST(MujocoAllocation, Walker2dStepDoesNotAllocate) {
  EXPECT_EQ(allocations_while_stepping<Walker2d>(), 0);
}
TEST(MujocoAllocation, HalfCheetahStepDoesNotAllocate) {
  EXPECT_EQ(allocations_while_stepping<HalfCheetah>(), 0);
}
TEST(MujocoAllocation, AntStepDoesNotAllocate) {
  EXPECT_EQ(allocations_while_stepping<Ant>(), 0);
}
TEST(MujocoAllocation, ModelStepDoesNotAllocate) {
  EXPECT_EQ(
      allocations_while_stepping<MjcfModel>({{"model", (shipped_model_directory() / "walker2d.xml").string()},
                                             {"height_body", std::string("torso")},
                                             {"height_range", std::vector<double>{0.8, 2.0}}}),
      0);
}
