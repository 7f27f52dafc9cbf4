// A-POIS (reference defaults) learns the classic cart-pole within 50 iterations on
// seeds 1 to 10.
#include "cartpole_seeds.hpp"

namespace {

TEST(CartpoleLearning, APoisBalancesWithinFiftyIterations) {
  const auto r = pois::testing::learn_cartpole("cartpole-classic-apois.toml", 50);
  EXPECT_GE(r.median(), 480.0);
  EXPECT_GE(r.at_least(450.0), 8);
}

}  // namespace
