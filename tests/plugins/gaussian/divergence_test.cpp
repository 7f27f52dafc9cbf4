#include <gtest/gtest.h>

#include <cmath>
#include <pois/gaussian.hpp>
#include <pois/rng.hpp>

#include "finite_difference.hpp"
#include "kl_divergence.hpp"
#include "renyi_divergence.hpp"

namespace {

using pois::gaussian_plugin::KlDivergence;
using pois::gaussian_plugin::RenyiDivergence;
using pois::testing::central_difference;
using pois::testing::relative_error;

// Random [mean; log std] columns with log std of p within [-spread_lo, spread_hi] of q's.
Eigen::MatrixXd random_dist(pois::Rng& rng, Eigen::Index d, Eigen::Index cols) {
  Eigen::MatrixXd m(2 * d, cols);
  for (Eigen::Index c = 0; c < cols; ++c)
    for (Eigen::Index j = 0; j < 2 * d; ++j) m(j, c) = j < d ? rng.normal() : 0.5 * rng.normal();
  return m;
}

Eigen::MatrixXd perturbed(pois::Rng& rng, const Eigen::MatrixXd& q, double mean_scale, double lo, double hi) {
  Eigen::MatrixXd p = q;
  const Eigen::Index d = q.rows() / 2;
  for (Eigen::Index c = 0; c < q.cols(); ++c)
    for (Eigen::Index j = 0; j < d; ++j) {
      p(j, c) += mean_scale * rng.normal();
      p(d + j, c) += rng.uniform(lo, hi);
    }
  return p;
}

void check_gradient(const pois::Divergence& div, const Eigen::MatrixXd& p, const Eigen::MatrixXd& q) {
  Eigen::VectorXd values(p.cols());
  Eigen::MatrixXd grad(p.rows(), p.cols());
  div.evaluate_with_gradient(p, q, values, grad);
  Eigen::VectorXd plain(p.cols());
  div.evaluate(p, q, plain);
  for (Eigen::Index c = 0; c < p.cols(); ++c) {
    EXPECT_NEAR(values(c), plain(c), 1e-12 * (1 + std::abs(plain(c))));
    auto f = [&](const Eigen::VectorXd& x) {
      Eigen::MatrixXd pc = x;
      Eigen::VectorXd v(1);
      div.evaluate(pc, q.col(c), v);
      return v(0);
    };
    const Eigen::VectorXd fd = central_difference(f, p.col(c));
    EXPECT_LT(relative_error(grad.col(c), fd), 1e-5)
        << "column " << c << "\nanalytic " << grad.col(c).transpose() << "\nfd " << fd.transpose();
  }
}

TEST(RenyiDivergence, GradientMatchesFiniteDifferences) {
  pois::Rng rng(11);
  for (double alpha : {0.5, 2.0, 3.0}) {
    const Eigen::MatrixXd q = random_dist(rng, 3, 4);
    // For alpha > 1 the target must stay narrower than sqrt(alpha/(alpha-1)) sigma_Q.
    const Eigen::MatrixXd p = perturbed(rng, q, 0.7, -0.4, 0.15);
    check_gradient(RenyiDivergence(alpha), p, q);
  }
}

TEST(KlDivergence, GradientMatchesFiniteDifferences) {
  pois::Rng rng(12);
  const Eigen::MatrixXd q = random_dist(rng, 3, 4);
  const Eigen::MatrixXd p = perturbed(rng, q, 0.7, -0.5, 0.5);
  check_gradient(KlDivergence(), p, q);
  EXPECT_EQ(KlDivergence().order(), 1.0);
}

TEST(RenyiDivergence, SecondOrderMatchesMonteCarloSecondMoment) {
  // d2(P||Q) = E_Q[w^2]; sigma_P < sigma_Q keeps Var_Q[w^2] finite (needs 4 sQ^2 > 3 sP^2).
  Eigen::MatrixXd q(4, 1), p(4, 1);
  q << 0.2, -0.1, std::log(1.0), std::log(0.8);
  p << 0.5, 0.1, std::log(0.9), std::log(0.75);
  RenyiDivergence d2(2.0);
  Eigen::VectorXd v(1);
  d2.evaluate(p, q, v);
  const double exact = std::exp(v(0));

  pois::Rng rng(5);
  const int m = 200000;
  double sum = 0.0, sum_sq = 0.0;
  double x[2];
  for (int i = 0; i < m; ++i) {
    pois::gaussian::sample(q.data(), 2, rng, x);
    const double w2 = std::exp(
        2.0 * (pois::gaussian::log_density(p.data(), x, 2) - pois::gaussian::log_density(q.data(), x, 2)));
    sum += w2;
    sum_sq += w2 * w2;
  }
  const double mean = sum / m, se = std::sqrt((sum_sq / m - mean * mean) / m);
  EXPECT_GT(exact, 1.05);  // the pair is not trivially close
  EXPECT_NEAR(mean, exact, 4.0 * se) << "exact " << exact << " mc " << mean << " se " << se;
}

TEST(RenyiDivergence, InfiniteNotNanWhenTargetTooWide) {
  RenyiDivergence d2(2.0);
  Eigen::MatrixXd q(2, 3), p(2, 3);
  // Column 0: sP^2 = 2 sQ^2 exactly (boundary); column 1: wider; column 2: fine.
  q << 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  p << 1.0, 0.0, 0.3, 0.5 * std::log(2.0), 1.0, 0.1;
  Eigen::VectorXd v(3);
  Eigen::MatrixXd g(2, 3);
  d2.evaluate(p, q, v);
  EXPECT_TRUE(std::isinf(v(0)) && v(0) > 0);
  EXPECT_TRUE(std::isinf(v(1)) && v(1) > 0);
  EXPECT_TRUE(std::isfinite(v(2)));
  d2.evaluate_with_gradient(p, q, v, g);
  EXPECT_TRUE(std::isinf(v(0)) && v(0) > 0);
  EXPECT_TRUE(std::isinf(v(1)) && v(1) > 0);
  EXPECT_FALSE(std::isnan(v(0)) || std::isnan(v(1)));
}

TEST(RenyiDivergence, ClosedFormOneDimension) {
  // D2(N(1, 0.5^2) || N(0, 1)) = 1/(2 - 0.25) - 0.5 [log 1.75 + log 0.25 - 0].
  RenyiDivergence d2(2.0);
  Eigen::MatrixXd p(2, 1), q(2, 1);
  p << 1.0, std::log(0.5);
  q << 0.0, 0.0;
  Eigen::VectorXd v(1);
  d2.evaluate(p, q, v);
  EXPECT_NEAR(v(0), 1.0 / 1.75 - 0.5 * (std::log(1.75) + std::log(0.25)), 1e-12);
}

TEST(RenyiDivergence, RefusesOrderOneAndPointsToKl) {
  try {
    RenyiDivergence d(1.0);
    FAIL() << "alpha = 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kl"), std::string::npos) << e.what();
  }
}

TEST(KlDivergence, ClosedFormAndRenyiLimit) {
  // KL(N(1, 2^2) || N(0, 1)) = log(1/2) + (4 + 1)/2 - 1/2.
  KlDivergence kl;
  Eigen::MatrixXd p(2, 1), q(2, 1);
  p << 1.0, std::log(2.0);
  q << 0.0, 0.0;
  Eigen::VectorXd v(1);
  kl.evaluate(p, q, v);
  EXPECT_NEAR(v(0), std::log(0.5) + 2.5 - 0.5, 1e-12);
  // Renyi of order alpha -> 1 tends to KL (p narrower so every order is finite).
  p << 0.7, std::log(0.8);
  kl.evaluate(p, q, v);
  Eigen::VectorXd r(1);
  RenyiDivergence(1.0 + 1e-6).evaluate(p, q, r);
  EXPECT_NEAR(r(0), v(0), 1e-5);
  EXPECT_GT(v(0), 0.0);
}

}  // namespace
