#include <gtest/gtest.h>

#include <cmath>
#include <pois/gaussian.hpp>
#include <pois/rng.hpp>

#include "finite_difference.hpp"
#include "pois/algorithms/importance_sampling.hpp"
#include "pois/algorithms/log_sum_exp.hpp"

namespace {

namespace est = pois::estimators;

// Q = N(0, 1), P = N(0.5, 0.8^2), f(x) = x + x^2: E_P[f] = 0.5 + 0.25 + 0.64.
constexpr double target_mean = 0.5 + 0.25 + 0.64;
void draw(pois::Rng& rng, int n, Eigen::VectorXd& l, Eigen::VectorXd& f) {
  const double q[2] = {0.0, 0.0}, p[2] = {0.5, std::log(0.8)};
  l.resize(n);
  f.resize(n);
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    l(i) = pois::gaussian::log_density(p, &x, 1) - pois::gaussian::log_density(q, &x, 1);
    f(i) = x + x * x;
  }
}

TEST(Estimators, ImportanceSamplingIsUnbiased) {
  pois::Rng rng(31);
  Eigen::VectorXd l, f, c(10);
  const int runs = 4000;
  double sum = 0.0, sum_sq = 0.0;
  for (int r = 0; r < runs; ++r) {
    draw(rng, 10, l, f);
    const double j = est::importance_sampling(l, f, c);
    sum += j;
    sum_sq += j * j;
  }
  const double mean = sum / runs, se = std::sqrt((sum_sq / runs - mean * mean) / runs);
  EXPECT_NEAR(mean, target_mean, 4.0 * se) << "se " << se;
}

TEST(Estimators, SelfNormalisedIsConsistent) {
  pois::Rng rng(32);
  Eigen::VectorXd l, f;
  double small_error = 0.0, large_error = 0.0;
  for (int n : {30, 100000}) {
    draw(rng, n, l, f);
    Eigen::VectorXd c(n);
    const double j = est::self_normalized(l, f, c);
    (n == 30 ? small_error : large_error) = std::abs(j - target_mean);
  }
  EXPECT_LT(large_error, 0.02);
  EXPECT_GT(small_error, large_error);
}

TEST(Estimators, CoefficientsAreDerivativesOfTheEstimates) {
  pois::Rng rng(33);
  Eigen::VectorXd l, f;
  draw(rng, 12, l, f);
  Eigen::VectorXd c(12);
  for (auto which : {est::Estimator::importance_sampling, est::Estimator::self_normalized}) {
    est::estimate(which, l, f, c);
    auto j = [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd tmp(12);
      return est::estimate(which, x, f, tmp);
    };
    EXPECT_LT(pois::testing::relative_error(c, pois::testing::central_difference(j, l)), 1e-5);
  }
  Eigen::VectorXd g = Eigen::VectorXd::Constant(12, 0.5);
  const double ess = est::effective_sample_size(l, 3.0, g);
  g.array() -= 0.5;
  g /= 3.0;
  EXPECT_NEAR(ess, est::effective_sample_size(l), 1e-12);
  auto e = [&](const Eigen::VectorXd& x) { return est::effective_sample_size(x); };
  EXPECT_LT(pois::testing::relative_error(g, pois::testing::central_difference(e, l)), 1e-5);
}

TEST(Estimators, EssEqualsNWhenTargetIsBehavioural) {
  const Eigen::VectorXd l = Eigen::VectorXd::Zero(37);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(37);
  EXPECT_NEAR(est::effective_sample_size(l, 1.0, g), 37.0, 1e-12);
  EXPECT_LT(g.norm(), 1e-12);
  // Equal weights at any level.
  EXPECT_NEAR(est::effective_sample_size(Eigen::VectorXd::Constant(37, -800.0)), 37.0, 1e-9);
  // One dominant weight: ESS -> 1.
  Eigen::VectorXd one = Eigen::VectorXd::Zero(37);
  one(3) = 60.0;
  EXPECT_NEAR(est::effective_sample_size(one), 1.0, 1e-12);
}

TEST(Estimators, ExtremeLogWeightsStayFinite) {
  Eigen::VectorXd l(4), f(4), w(4), c(4);
  l << 1000.0, -1000.0, 999.0, 0.0;
  f << 1.0, 2.0, 3.0, 4.0;
  EXPECT_NEAR(est::log_sum_exp(l), 1000.0 + std::log1p(std::exp(-1.0)), 1e-12);
  est::normalized_weights(l, w);
  EXPECT_TRUE(w.allFinite());
  EXPECT_NEAR(w.sum(), 1.0, 1e-15);
  EXPECT_NEAR(w(0), 1.0 / (1.0 + std::exp(-1.0)), 1e-12);
  const double sn = est::self_normalized(l, f, c);
  EXPECT_TRUE(std::isfinite(sn) && c.allFinite());
  EXPECT_NEAR(sn, w(0) * 1.0 + w(2) * 3.0, 1e-12);
  const double ess = est::effective_sample_size(l);
  EXPECT_TRUE(std::isfinite(ess));
  EXPECT_GE(ess, 1.0);
  EXPECT_LE(ess, 4.0);
  l << -1000.0, -1000.0, -1001.0, -1002.0;
  est::normalized_weights(l, w);
  EXPECT_TRUE(w.allFinite());
  EXPECT_NEAR(w.sum(), 1.0, 1e-15);
  // IS of tiny weights underflows to a finite 0, never NaN.
  EXPECT_TRUE(std::isfinite(est::importance_sampling(l, f, c)));
}

}  // namespace
