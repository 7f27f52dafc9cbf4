// The hand-written P-POIS baseline is a real algorithm: exact gradient, correct task,
// and it learns the cart-pole.
#include <gtest/gtest.h>

#include <cmath>

#include "handwritten_ppois.hpp"

namespace {

namespace hw = pois::handwritten;

// A synthetic batch drawn at rho with returns depending on theta.
hw::Bound synthetic_bound(const hw::Rho& rho) {
  hw::Bound f(40, 0.4);
  pois::Rng rng(7);
  for (std::size_t i = 0; i < f.episodes(); ++i) {
    double* th = f.thetas() + i * hw::weights;
    double r = 0.0;
    for (int j = 0; j < hw::weights; ++j) {
      th[j] = rho[j] + std::exp(rho[hw::weights + j]) * rng.normal();
      r += (j + 1) * th[j];
    }
    f.returns()[i] = 50.0 + 10.0 * r;
  }
  f.begin(rho);
  return f;
}

hw::Rho some_rho() {
  hw::Rho rho{};
  for (int k = 0; k < hw::dimension; ++k) rho[k] = 0.1 * (k % 3) - (k >= hw::weights ? 0.2 : 0.0);
  return rho;
}

TEST(HandwrittenBound, AtTheBehaviourIsTheMeanReturnWithUnitDivergence) {
  const hw::Rho rho = some_rho();
  hw::Bound f = synthetic_bound(rho);
  double mean = 0.0, max_abs = 0.0;
  for (std::size_t i = 0; i < f.episodes(); ++i) {
    mean += f.returns()[i] / static_cast<double>(f.episodes());
    max_abs = std::max(max_abs, std::abs(f.returns()[i]));
  }
  const auto v = f.evaluate(rho, nullptr);
  EXPECT_NEAR(v.estimate, mean, 1e-9);
  EXPECT_NEAR(v.d2, 1.0, 1e-12);
  EXPECT_NEAR(v.bound, mean - max_abs * std::sqrt(0.6 / 0.4) * std::sqrt(1.0 / 40.0), 1e-9);
}

TEST(HandwrittenBound, DivergenceOfAMeanShiftIsExpOfTheMahalanobisDistance) {
  const hw::Rho rho = some_rho();
  hw::Bound f = synthetic_bound(rho);
  hw::Rho x = rho;
  x[1] += 0.3;  // sigma_1 = exp(-0.1)
  x[4] -= 0.2;  // sigma_4 = exp(0.1 - 0.2)
  const double expected =
      std::exp(0.09 / std::exp(2.0 * rho[hw::weights + 1]) + 0.04 / std::exp(2.0 * rho[hw::weights + 4]));
  EXPECT_NEAR(f.evaluate(x, nullptr).d2, expected, 1e-12);
  x[hw::weights] = rho[hw::weights] + 0.5 * std::log(2.0) + 1e-9;  // v <= 0: d2 overflows
  EXPECT_TRUE(std::isinf(f.evaluate(x, nullptr).d2));
  EXPECT_TRUE(std::isinf(f.evaluate(x, nullptr).bound));
}

TEST(HandwrittenBound, GradientMatchesCentralFiniteDifferences) {
  const hw::Rho rho = some_rho();
  hw::Bound f = synthetic_bound(rho);
  hw::Rho x = rho;
  for (int k = 0; k < hw::dimension; ++k) x[k] += 0.05 * ((k * 7) % 5 - 2);
  hw::Rho g;
  f.evaluate(x, &g);
  const double h = 1e-5;
  for (int k = 0; k < hw::dimension; ++k) {
    hw::Rho xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    const double fd = (f.evaluate(xp, nullptr).bound - f.evaluate(xm, nullptr).bound) / (2.0 * h);
    EXPECT_LT(std::abs(g[k] - fd), 1e-5 * std::max(1.0, std::abs(fd))) << "coordinate " << k;
  }
}

TEST(HandwrittenBound, PartsGradientsMatchCentralFiniteDifferences) {
  const hw::Rho rho = some_rho();
  hw::Bound f = synthetic_bound(rho);
  hw::Rho x = rho;
  for (int k = 0; k < hw::dimension; ++k) x[k] += 0.04 * ((k * 3) % 5 - 2);
  hw::Rho g;
  hw::Bound::Parts parts;
  f.evaluate(x, &g, &parts);
  const double h = 1e-5;
  for (int k = 0; k < hw::dimension; ++k) {
    hw::Rho xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    const auto p = f.evaluate(xp, nullptr), m = f.evaluate(xm, nullptr);
    const double fd_j = (p.estimate - m.estimate) / (2.0 * h), fd_d2 = (p.d2 - m.d2) / (2.0 * h);
    EXPECT_LT(std::abs(parts.estimate_gradient[k] - fd_j), 1e-5 * std::max(1.0, std::abs(fd_j))) << k;
    EXPECT_LT(std::abs(parts.divergence_gradient[k] - fd_d2), 1e-5 * std::max(1.0, std::abs(fd_d2))) << k;
  }
}

TEST(HandwrittenCartPole, FollowsTheClassicDynamics) {
  hw::CartPole env;  // upright at rest: a push accelerates the cart and tips the pole back
  EXPECT_FALSE(env.step(1.0));
  EXPECT_DOUBLE_EQ(env.x, 0.0);  // explicit Euler: position uses the old velocity
  // x_acc = (F - ml theta_acc) / M, theta_acc = -F/M / (l (4/3 - m/M)).
  const double theta_acc = -(10.0 / 1.1) / (0.5 * (4.0 / 3.0 - 0.1 / 1.1));
  EXPECT_NEAR(env.theta_dot, 0.02 * theta_acc, 1e-12);
  EXPECT_NEAR(env.x_dot, 0.02 * (10.0 / 1.1 - 0.05 * theta_acc / 1.1), 1e-12);
  hw::CartPole saturated;
  saturated.step(5.0);
  EXPECT_DOUBLE_EQ(saturated.x_dot, env.x_dot);  // force clipped to 10
  hw::CartPole falling;
  falling.theta = 12.0 * 3.14159265358979323846 / 180.0 - 1e-6;
  falling.theta_dot = 0.1;
  EXPECT_TRUE(falling.step(0.0));
  hw::CartPole off_track;
  off_track.x = 2.39;
  off_track.x_dot = 1.0;
  EXPECT_TRUE(off_track.step(0.0));
}

TEST(HandwrittenPpois, IsDeterministicInTheSeed) {
  const auto a = hw::run_handwritten_ppois(3, 3, 20, 200);
  const auto b = hw::run_handwritten_ppois(3, 3, 20, 200);
  const auto c = hw::run_handwritten_ppois(4, 3, 20, 200);
  EXPECT_EQ(a.mean_returns, b.mean_returns);
  EXPECT_EQ(a.timesteps, b.timesteps);
  EXPECT_NE(a.mean_returns, c.mean_returns);
}

TEST(HandwrittenPpois, LearnsTheCartPoleWithinTwentyIterations) {
  int learned = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto r = hw::run_handwritten_ppois(seed, 20, 100, 500);
    double best = 0.0;
    for (double m : r.mean_returns) best = std::max(best, m);
    EXPECT_LT(r.mean_returns.front(), 200.0) << "seed " << seed;  // an untrained start
    if (best >= 450.0) ++learned;
    std::printf("seed %d: first %.1f best %.1f last %.1f\n", static_cast<int>(seed), r.mean_returns.front(),
                best, r.mean_returns.back());
  }
  EXPECT_GE(learned, 4);
}

}  // namespace
