// Every bound's gradient (5 bounds x IS/SN x centred or not) for both surrogates, and the
// estimate and divergence parts, against central finite differences.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "a_pois.hpp"
#include "finite_difference.hpp"
#include "p_pois.hpp"
#include "renyi_divergence.hpp"
#include "toy_problems.hpp"

namespace {

using pois::Derivatives;
using pois::SurrogatePoint;
using pois::testing::central_difference;
using pois::testing::relative_error;

struct Case {
  pois::BoundKind bound;
  pois::estimators::Estimator estimator;
  bool centred;
  std::string name() const {
    return std::string(pois::bound_name(bound)) +
           (estimator == pois::estimators::Estimator::importance_sampling ? "/is" : "/sn") +
           (centred ? "/centred" : "/raw");
  }
};

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (auto b : {pois::BoundKind::plain, pois::BoundKind::max_d2, pois::BoundKind::std_d2,
                 pois::BoundKind::max_ess, pois::BoundKind::std_ess})
    for (auto e :
         {pois::estimators::Estimator::importance_sampling, pois::estimators::Estimator::self_normalized})
      for (bool c : {false, true}) cases.push_back({b, e, c});
  return cases;
}

pois::PoisSettings settings_for(const Case& c) {
  pois::PoisSettings s;
  s.bound = c.bound;
  s.estimator = c.estimator;
  s.center_returns = c.centred;
  s.delta = 0.3;
  return s;
}

void check_surrogate(pois::BoundSurrogate& f, const Eigen::VectorXd& x, const std::string& what) {
  SurrogatePoint at;
  ASSERT_TRUE(f.evaluate(x, at, Derivatives::value_gradient_and_parts)) << what;
  SurrogatePoint value_only;
  ASSERT_TRUE(f.evaluate(x, value_only, Derivatives::value_and_gradient));
  EXPECT_NEAR(value_only.value, at.value, 1e-12 * (1 + std::abs(at.value)));
  EXPECT_LT(relative_error(value_only.gradient, at.gradient), 1e-14) << what;
  auto part = [&](int which) {
    return [&f, which](const Eigen::VectorXd& y) {
      SurrogatePoint p;
      f.evaluate(y, p, Derivatives::value_only);
      return which == 0 ? p.value : which == 1 ? p.estimate : p.divergence;
    };
  };
  const Eigen::VectorXd fd_value = central_difference(part(0), x, 1e-6);
  const Eigen::VectorXd fd_estimate = central_difference(part(1), x, 1e-6);
  const Eigen::VectorXd fd_divergence = central_difference(part(2), x, 1e-6);
  EXPECT_LT(relative_error(at.gradient, fd_value), 1e-5)
      << what << "\nanalytic " << at.gradient.transpose() << "\nfd       " << fd_value.transpose();
  EXPECT_LT(relative_error(at.estimate_gradient, fd_estimate), 1e-5) << what;
  EXPECT_LT(relative_error(at.divergence_gradient, fd_divergence), 1e-5) << what;
  EXPECT_GT(at.gradient.norm(), 1e-6) << what;  // not a vacuous comparison
}

TEST(PPoisSurrogate, EveryBoundGradientMatchesFiniteDifferences) {
  pois::Rng rng(41);
  auto nu = pois::testing::make_hyperpolicy(3);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  Eigen::VectorXd rho(6);
  rho << 0.3, -0.2, 0.1, std::log(0.8), std::log(1.2), std::log(1.0);
  Eigen::VectorXd opt(3);
  opt << 1.0, 0.5, -1.0;
  const pois::Batch batch = pois::testing::parameter_batch(
      nu, rho, 25, [&](const Eigen::VectorXd& t) { return 3.0 - (t - opt).squaredNorm(); }, 0.1, rng);
  for (const Case& c : all_cases()) {
    pois::PPoisSurrogate f(nu, d2, settings_for(c));
    f.prepare(rho, batch.parameters, batch.returns);
    Eigen::VectorXd x = rho;
    for (Eigen::Index j = 0; j < 3; ++j) x(j) += 0.2 * rng.normal();
    for (Eigen::Index j = 3; j < 6; ++j) x(j) += 0.1 * rng.normal();
    check_surrogate(f, x, "p-pois " + c.name());
  }
}

TEST(APoisSurrogate, EveryBoundGradientMatchesFiniteDifferences) {
  pois::Rng rng(42);
  auto policy = pois::testing::make_policy(2, 2, true);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  Eigen::VectorXd theta(8);
  theta << 0.2, -0.1, 0.3, 0.1, 0.0, 0.1, std::log(0.7), std::log(1.1);
  Eigen::MatrixXd gain(2, 2);
  gain << 1.0, -0.5, 0.3, 0.8;
  const pois::Batch batch = pois::testing::action_batch(policy, theta, gain, 12, 3, rng);
  for (const Case& c : all_cases()) {
    pois::APoisSurrogate f(policy, d2, settings_for(c));
    f.prepare(theta, batch);
    Eigen::VectorXd x = theta;
    for (Eigen::Index j = 0; j < 6; ++j) x(j) += 0.1 * rng.normal();
    for (Eigen::Index j = 6; j < 8; ++j) x(j) += 0.05 * rng.normal();
    check_surrogate(f, x, "a-pois " + c.name());
  }
}

TEST(APoisSurrogate, BehaviouralPointHasUnitDivergenceAndFullEss) {
  pois::Rng rng(43);
  auto policy = pois::testing::make_policy(2, 1);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  Eigen::VectorXd theta(3);
  theta << 0.5, -0.5, 0.0;
  const pois::Batch batch =
      pois::testing::action_batch(policy, theta, Eigen::MatrixXd::Ones(1, 2), 20, 4, rng);
  pois::PoisSettings s = pois::a_pois_defaults();
  pois::APoisSurrogate f(policy, d2, s);
  f.prepare(theta, batch);
  f.set_diagnostics(true);
  SurrogatePoint at;
  ASSERT_TRUE(f.evaluate(theta, at, Derivatives::value_only));
  EXPECT_NEAR(at.divergence, 1.0, 1e-12);
  EXPECT_NEAR(f.last_ess(), 20.0, 1e-9);
  EXPECT_NEAR(at.estimate, 0.0, 1e-12);  // centred returns, all weights 1
  // L = J - lambda sqrt(1/N), lambda = max|R - mean| sqrt((1-delta)/delta).
  const Eigen::VectorXd centred = batch.returns.array() - batch.returns.mean();
  const double lambda = centred.cwiseAbs().maxCoeff() * std::sqrt((1 - s.delta) / s.delta);
  EXPECT_NEAR(at.value, -lambda / std::sqrt(20.0), 1e-12);
}

TEST(APoisSurrogate, NaturalDirectionSolvesTheEstimatedFisherSystem) {
  pois::Rng rng(44);
  auto policy = pois::testing::make_policy(2, 1, true);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  Eigen::VectorXd theta(4);
  theta << 0.2, -0.3, 0.1, std::log(0.9);
  const pois::Batch batch =
      pois::testing::action_batch(policy, theta, Eigen::MatrixXd::Ones(1, 2), 15, 3, rng);
  pois::PoisSettings s = pois::a_pois_defaults();
  s.natural_gradient = true;
  s.cg_iterations = 20;  // exact for a 4-dimensional system
  pois::APoisSurrogate f(policy, d2, s);
  f.prepare(theta, batch);
  Eigen::VectorXd x = theta;
  x(0) += 0.1;
  x(3) -= 0.05;
  SurrogatePoint at;
  ASSERT_TRUE(f.evaluate(x, at, Derivatives::value_and_gradient));
  Eigen::VectorXd n;
  f.direction(x, at.gradient, n);

  // F built independently: g_i by finite differences of episode i's log-likelihood.
  const Eigen::Index episodes = 15;
  Eigen::MatrixXd scores(4, episodes);
  Eigen::VectorXd log_w(episodes);
  for (Eigen::Index i = 0; i < episodes; ++i) {
    const auto lo = static_cast<Eigen::Index>(batch.offsets[static_cast<std::size_t>(i)]);
    const auto len = static_cast<Eigen::Index>(batch.offsets[static_cast<std::size_t>(i) + 1]) - lo;
    auto loglik = [&](const Eigen::VectorXd& y) {
      Eigen::MatrixXd dist(2, len);
      policy.forward(y, batch.observations.middleCols(lo, len), dist);
      double l = 0.0;
      for (Eigen::Index k = 0; k < len; ++k)
        l += pois::gaussian::log_density(dist.col(k).data(), batch.actions.col(lo + k).data(), 1);
      return l;
    };
    scores.col(i) = central_difference(loglik, x);
    log_w(i) = loglik(x) - loglik(theta);
  }
  const Eigen::VectorXd w = (log_w.array() - log_w.maxCoeff()).exp();
  const Eigen::VectorXd wt = w / w.sum();
  const Eigen::MatrixXd fisher =
      scores * wt.asDiagonal() * scores.transpose() + s.fisher_damping * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::VectorXd expected = fisher.ldlt().solve(at.gradient);
  EXPECT_LT(relative_error(n, expected), 1e-6) << n.transpose() << "\n" << expected.transpose();
  EXPECT_GT(relative_error(n, at.gradient), 1e-3);  // it is not the plain gradient
}

}  // namespace
