// The deep components allocate nothing per call once their scratch has grown: counted by
// replacing the malloc family in this executable only (as tests/algorithms/allocation_test).
#include <gtest/gtest.h>

#include <pois/component.hpp>
#include <pois/rng.hpp>

#include "allocation_counter.hpp"
#include "mlp_controller.hpp"
#include "mlp_policy.hpp"
#include "spaces.hpp"

using pois::testing::count_allocations;

namespace {

using pois::testing::spaces;

TEST(MlpAllocation, CounterSeesEigenAllocations) {
  EXPECT_GT(count_allocations([] {
              Eigen::VectorXd v = Eigen::VectorXd::Random(100);
              EXPECT_GT(v.size(), 0);
            }),
            0);
}

TEST(MlpAllocation, PolicyForwardAndBackwardDoNotAllocateAfterWarmUp) {
  using pois::gaussian_plugin::MlpPolicy;
  MlpPolicy policy(pois::Params::defaults(MlpPolicy::schema()), spaces(4, 1));
  pois::Rng rng(3);
  const Eigen::VectorXd theta = policy.initial_parameters(rng);
  const Eigen::MatrixXd s = Eigen::MatrixXd::Random(4, 300);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Random(2, 300);
  Eigen::MatrixXd dist(2, 300);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(theta.size());
  policy.forward(theta, s, dist);
  policy.backward(theta, s, u, g);
  EXPECT_EQ(count_allocations([&] {
              for (int i = 0; i < 3; ++i) {
                policy.forward(theta, s, dist);
                policy.backward(theta, s, u, g);
                // Narrower calls (per-episode backward passes, sampler lanes) reuse the scratch.
                policy.forward(theta, s.leftCols(16), dist.leftCols(16));
                policy.backward(theta, s.middleCols(10, 90), u.middleCols(10, 90), g);
              }
            }),
            0);
}

TEST(MlpAllocation, ControllerActDoesNotAllocate) {
  using pois::gaussian_plugin::MlpController;
  MlpController controller(pois::Params::defaults(MlpController::schema()), spaces(11, 1));
  pois::Rng rng(4);
  Eigen::MatrixXd thetas(static_cast<Eigen::Index>(controller.parameter_count()), 16);
  for (Eigen::Index k = 0; k < 16; ++k) thetas.col(k) = controller.initial_parameters(rng);
  const Eigen::MatrixXd s = Eigen::MatrixXd::Random(11, 16);
  Eigen::MatrixXd a(1, 16);
  EXPECT_EQ(count_allocations([&] {
              for (int i = 0; i < 5; ++i) controller.act(thetas, s, a);
            }),
            0);
}

}  // namespace
