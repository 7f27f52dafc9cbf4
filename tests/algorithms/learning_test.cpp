// update() moves the behavioural parameters to the optimum of toy problems, with batches
// built by hand (no sampler): P-POIS on a concave quadratic of theta, A-POIS on a short-
// horizon linear-Gaussian regulation problem.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "a_pois.hpp"
#include "p_pois.hpp"
#include "parabolic_line_search.hpp"
#include "renyi_divergence.hpp"
#include "toy_problems.hpp"

namespace {

void learn_quadratic(pois::BoundKind bound, pois::estimators::Estimator estimator) {
  auto nu = pois::testing::make_hyperpolicy(2);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  pois::linesearch_plugin::ParabolicLineSearch ls(2.0, 1e-4, 30);
  Eigen::VectorXd opt(2);
  opt << 1.5, -1.0;
  const auto reward = [&](const Eigen::VectorXd& t) { return 10.0 - (t - opt).squaredNorm(); };
  pois::AlgorithmComponents c;
  c.hyperpolicy = &nu;
  c.divergence = &d2;
  c.step_rule = &ls;
  c.initial_parameters = nu.initial_parameters(Eigen::VectorXd::Zero(2));
  pois::PoisSettings settings = pois::p_pois_defaults();
  settings.bound = bound;
  settings.estimator = estimator;
  pois::PPois alg(settings, c);
  pois::Rng rng(61);
  for (int it = 0; it < 40; ++it) {
    const pois::Batch batch = pois::testing::parameter_batch(nu, alg.parameters(), 100, reward, 0.1, rng);
    const pois::IterationReport r = alg.update(batch);
    ASSERT_TRUE(alg.parameters().allFinite());
    if (std::getenv("POIS_TEST_VERBOSE"))
      std::printf("%2d mean %+.3f %+.3f std %.3f %.3f bound %.3f->%.3f iters %d evals %d\n", it,
                  alg.parameters()(0), alg.parameters()(1), std::exp(alg.parameters()(2)),
                  std::exp(alg.parameters()(3)), r.bound_start, r.bound, r.offline_iterations, r.evaluations);
  }
  EXPECT_LT((alg.parameters().head(2) - opt).norm(), 0.2) << alg.parameters().transpose();
  EXPECT_LT(std::exp(alg.parameters()(2)), 1.0);  // exploration shrinks near the optimum
}

TEST(PPoisLearning, ReachesTheMaximiserOfAConcaveQuadratic) {
  learn_quadratic(pois::BoundKind::max_d2, pois::estimators::Estimator::self_normalized);
}
// (Plain IS is unbounded above here: collapsing sigma onto the best sample makes its weight
// grow like sigma^-d, faster than any of the penalties, so the variants are paired with SN.)
TEST(PPoisLearning, ReachesTheMaximiserWithEssBound) {
  learn_quadratic(pois::BoundKind::max_ess, pois::estimators::Estimator::self_normalized);
}
TEST(PPoisLearning, ReachesTheMaximiserWithStdD2Bound) {
  learn_quadratic(pois::BoundKind::std_d2, pois::estimators::Estimator::self_normalized);
}

void learn_linear_gain(bool natural_gradient, pois::BoundKind bound) {
  auto policy = pois::testing::make_policy(2, 1);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  pois::linesearch_plugin::ParabolicLineSearch ls(2.0, 1e-4, 30);
  Eigen::MatrixXd gain(1, 2);
  gain << 0.8, -0.5;
  pois::Rng rng(62);
  pois::AlgorithmComponents c;
  c.policy = &policy;
  c.divergence = &d2;
  c.step_rule = &ls;
  c.initial_parameters = policy.initial_parameters(rng);
  pois::PoisSettings settings = pois::a_pois_defaults();
  settings.natural_gradient = natural_gradient;
  settings.bound = bound;
  pois::APois alg(settings, c);
  for (int it = 0; it < 40; ++it) {
    const pois::Batch batch = pois::testing::action_batch(policy, alg.parameters(), gain, 100, 3, rng);
    const pois::IterationReport r = alg.update(batch);
    ASSERT_TRUE(alg.parameters().allFinite());
    if (std::getenv("POIS_TEST_VERBOSE"))
      std::printf("%2d W %+.3f %+.3f std %.3f bound %.3f->%.3f iters %d evals %d rb %d\n", it,
                  alg.parameters()(0), alg.parameters()(1), std::exp(alg.parameters()(2)), r.bound_start,
                  r.bound, r.offline_iterations, r.evaluations, r.rollbacks);
  }
  EXPECT_LT((alg.parameters().head(2) - gain.transpose()).norm(), 0.15) << alg.parameters().transpose();
}

TEST(APoisLearning, ReachesTheOptimalLinearGain) {
  learn_linear_gain(false, pois::BoundKind::max_d2);
}
TEST(APoisLearning, ReachesTheOptimalLinearGainWithNaturalGradient) {
  learn_linear_gain(true, pois::BoundKind::max_d2);
}
TEST(APoisLearning, ReachesTheOptimalLinearGainWithEssBound) {
  learn_linear_gain(false, pois::BoundKind::std_ess);
}

}  // namespace
