// Both critics predict without allocating once warmed up (counted by replacing the malloc
// family in this executable only, as tests/algorithms/allocation_test).
#include <gtest/gtest.h>

#include <pois/value_function_fit.hpp>
#include "allocation_counter.hpp"
#include "linear_feature_baseline.hpp"
#include "mlp_value_function.hpp"

namespace {

template <class V>
void expect_allocation_free_predict() {
  pois::Context c;
  c.observation_space = pois::Box::unbounded(4);
  V v(pois::Params::defaults(V::schema()), c);
  const Eigen::MatrixXd obs = Eigen::MatrixXd::Random(4, 700);
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(700, 0, 699);
  const Eigen::VectorXd y = obs.colwise().sum().transpose();
  pois::Rng rng(1);
  pois::fit_in_one_block(v, obs, t, y, rng);
  Eigen::VectorXd values(700);
  v.predict(obs, t, values);
  EXPECT_EQ(pois::testing::count_allocations([&] {
              for (int i = 0; i < 3; ++i) {
                v.predict(obs, t, values);
                v.predict(obs.leftCols(7), t.head(7), values.head(7));
              }
            }),
            0);
}

}  // namespace

TEST(CriticAllocation, LinearFeaturePredictDoesNotAllocate) {
  expect_allocation_free_predict<pois::critics_plugin::LinearFeatureBaseline>();
}

TEST(CriticAllocation, MlpPredictDoesNotAllocateAfterWarmUp) {
  expect_allocation_free_predict<pois::critics_plugin::MlpValueFunction>();
}
