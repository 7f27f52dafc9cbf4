// P-POIS learns the classic cart-pole within 20 iterations on seeds 1 to 10, with the
// parabolic line search (the default experiment) and with NLopt's trust region.
#include "cartpole_seeds.hpp"

namespace {

TEST(CartpoleLearning, PPoisBalancesWithinTwentyIterations) {
  const auto r = pois::testing::learn_cartpole("cartpole-classic-ppois.toml", 20);
  EXPECT_GE(r.median(), 495.0);
  EXPECT_GE(r.at_least(450.0), 8);
}

TEST(CartpoleLearning, PPoisWithTheNloptTrustRegionBalancesWithinTwentyIterations) {
  const auto r = pois::testing::learn_cartpole("cartpole-classic-ppois-nlopt.toml", 20);
  EXPECT_GE(r.median(), 480.0);
  EXPECT_GE(r.at_least(450.0), 8);
}

}  // namespace
