// rllab's LinearFeatureBaseline: features, exact recovery, regularisation escalation, state.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <pois/value_function_fit.hpp>
#include "linear_feature_baseline.hpp"
#include "ridge_regression.hpp"

namespace {

using pois::critics_plugin::LinearFeatureBaseline;
using pois::critics_plugin::solve_ridge;

pois::Context context(std::size_t obs_dim) {
  pois::Context c;
  c.observation_space = pois::Box::unbounded(obs_dim);
  return c;
}

LinearFeatureBaseline make(std::size_t obs_dim, double reg_coeff = 1e-5) {
  pois::Params p = pois::Params::defaults(LinearFeatureBaseline::schema());
  p.set("reg_coeff", reg_coeff);
  return LinearFeatureBaseline(p, context(obs_dim));
}

// A batch of `episodes` episodes of `length` steps: uniform observations in [-lo, lo].
struct Batch {
  Eigen::MatrixXd observations;
  Eigen::VectorXd time_steps;
};

Batch batch(std::size_t obs_dim, int episodes, int length, double range, std::uint64_t seed) {
  pois::Rng rng(seed);
  Batch b;
  const Eigen::Index t = episodes * length;
  b.observations.resize(static_cast<Eigen::Index>(obs_dim), t);
  b.time_steps.resize(t);
  for (Eigen::Index k = 0; k < t; ++k) {
    for (Eigen::Index i = 0; i < b.observations.rows(); ++i)
      b.observations(i, k) = rng.uniform(-range, range);
    b.time_steps(k) = static_cast<double>(k % length);
  }
  return b;
}

// rllab's features, written out independently: [o, o^2, al, al^2, al^3, 1], al = t / 100.
Eigen::VectorXd rllab_features(const Eigen::VectorXd& s, double t) {
  const Eigen::Index n = s.size();
  Eigen::VectorXd phi(2 * n + 4);
  const Eigen::VectorXd o = s.cwiseMax(-10.0).cwiseMin(10.0);
  const double al = t / 100.0;
  phi << o, o.cwiseAbs2(), al, al * al, al * al * al, 1.0;
  return phi;
}

Eigen::VectorXd in_span(const Batch& b, const Eigen::VectorXd& c) {
  Eigen::VectorXd y(b.time_steps.size());
  for (Eigen::Index k = 0; k < y.size(); ++k)
    y(k) = c.dot(rllab_features(b.observations.col(k), b.time_steps(k)));
  return y;
}

}  // namespace

TEST(LinearFeature, PredictsZeroBeforeTheFirstFit) {
  auto v = make(2);
  const Batch b = batch(2, 1, 10, 1.0, 1);
  Eigen::VectorXd values = Eigen::VectorXd::Constant(10, 7.0);
  v.predict(b.observations, b.time_steps, values);
  EXPECT_TRUE(values.isZero(0.0));
  EXPECT_EQ(v.state(), Eigen::VectorXd::Zero(2 * 2 + 4));
}

TEST(LinearFeature, RecoversAFunctionInItsSpan) {
  const Batch b = batch(3, 5, 200, 3.0, 2);
  pois::Rng rng(3);
  Eigen::VectorXd c(10);
  for (Eigen::Index j = 0; j < c.size(); ++j) c(j) = rng.normal();
  const Eigen::VectorXd y = in_span(b, c);
  // A vanishing regularisation: the ridge solution is the exact least-squares one.
  auto exact = make(3, 1e-12);
  pois::fit_in_one_block(exact, b.observations, b.time_steps, y, rng);
  EXPECT_EQ(exact.last_regularisation(), 1e-12) << "a well-posed design must not escalate";
  EXPECT_LT((exact.state() - c).cwiseAbs().maxCoeff(), 1e-8) << exact.state().transpose();
  // rllab's reg_coeff 1e-5 biases the coefficients only slightly; predictions on new inputs still match.
  auto rllab = make(3);
  pois::fit_in_one_block(rllab, b.observations, b.time_steps, y, rng);
  EXPECT_EQ(rllab.last_regularisation(), 1e-5);
  const Batch fresh = batch(3, 2, 200, 3.0, 4);
  const Eigen::VectorXd expected = in_span(fresh, c);
  Eigen::VectorXd values(fresh.time_steps.size());
  exact.predict(fresh.observations, fresh.time_steps, values);
  EXPECT_LT((values - expected).cwiseAbs().maxCoeff(), 1e-8);
  rllab.predict(fresh.observations, fresh.time_steps, values);
  EXPECT_LT((values - expected).cwiseAbs().maxCoeff(), 1e-6 * expected.cwiseAbs().maxCoeff());
}

TEST(LinearFeature, ClipsObservationsToTen) {
  const Batch b = batch(1, 2, 50, 3.0, 5);
  pois::Rng rng(6);
  Eigen::VectorXd y = b.observations.row(0).transpose() + b.time_steps / 100.0;
  auto v = make(1);
  pois::fit_in_one_block(v, b.observations, b.time_steps, y, rng);
  Eigen::MatrixXd far(1, 3), clipped(1, 3);
  far << -1e6, 10.5, 1e300;
  clipped << -10, 10, 10;
  const Eigen::VectorXd t = Eigen::VectorXd::Constant(3, 7.0);
  Eigen::VectorXd a(3), bb(3);
  v.predict(far, t, a);
  v.predict(clipped, t, bb);
  EXPECT_EQ(a, bb);
}

TEST(LinearFeature, RidgeEscalatesOnASingularDesignUntilFinite) {
  // Two identical features of size 1e6: F F^T = 1e12 [[1, 1], [1, 1]] is singular, and
  // 1e-5 is below half an ulp of 1e12, so A + 1e-5 I rounds to the singular matrix and
  // its Cholesky factor does not exist. 1e-4 survives the rounding.
  Eigen::MatrixXd a = Eigen::MatrixXd::Constant(2, 2, 1e12);
  Eigen::VectorXd b = Eigen::VectorXd::Constant(2, 2e12);
  const auto s = solve_ridge(a, b, 1e-5, 5);
  ASSERT_EQ(s.coefficients.size(), 2);
  EXPECT_EQ(s.attempts, 2);
  EXPECT_DOUBLE_EQ(s.regularisation, 1e-4);
  EXPECT_TRUE(s.coefficients.allFinite());
  // The solution still explains the data: one sample, features (1e6, 1e6), target 2e6.
  EXPECT_NEAR(1e6 * s.coefficients.sum(), 2e6, 1e-3);
  // Without escalation (one attempt), the same system has no solution.
  EXPECT_EQ(solve_ridge(a, b, 1e-5, 1).coefficients.size(), 0);
}

TEST(LinearFeature, RidgeGivesUpAfterItsAttempts) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Constant(1, 1, -1.0);  // never positive definite
  const auto s = solve_ridge(a, Eigen::VectorXd::Ones(1), 1e-5, 5);
  EXPECT_EQ(s.coefficients.size(), 0);
  EXPECT_EQ(s.attempts, 5);
  EXPECT_DOUBLE_EQ(s.regularisation, 1e-1);
}

TEST(LinearFeature, AFitWithoutFiniteSolutionIsAClearError) {
  // Time steps whose cube overflows: the normal matrix is infinite at every regularisation.
  auto v = make(1);
  Eigen::MatrixXd obs = Eigen::MatrixXd::Ones(1, 3);
  Eigen::VectorXd t(3), y = Eigen::VectorXd::Ones(3);
  t << 0, 1, 1e110;
  pois::Rng rng(1);
  try {
    pois::fit_in_one_block(v, obs, t, y, rng);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no finite solution"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(v.state().isZero(0.0)) << "a failed fit leaves the previous coefficients";
}

TEST(LinearFeature, RefusesBadShapesAndNonFiniteInputs) {
  auto v = make(2);
  pois::Rng rng(1);
  Eigen::MatrixXd obs = Eigen::MatrixXd::Zero(2, 4);
  Eigen::VectorXd t = Eigen::VectorXd::Zero(4), y = Eigen::VectorXd::Zero(4),
                  short_y = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(pois::fit_in_one_block(v, obs, t, short_y, rng), std::invalid_argument);
  EXPECT_THROW(pois::fit_in_one_block(v, Eigen::MatrixXd::Zero(3, 4), t, y, rng), std::invalid_argument);
  EXPECT_THROW(
      pois::fit_in_one_block(v, Eigen::MatrixXd::Zero(2, 0), Eigen::VectorXd(), Eigen::VectorXd(), rng),
      std::invalid_argument);
  y(2) = std::nan("");
  EXPECT_THROW(pois::fit_in_one_block(v, obs, t, y, rng), std::invalid_argument);
  EXPECT_THROW(v.predict(obs, t, short_y), std::invalid_argument);
  EXPECT_THROW(v.restore(Eigen::VectorXd::Zero(5)), std::invalid_argument);
  EXPECT_THROW(
      LinearFeatureBaseline(pois::Params::defaults(LinearFeatureBaseline::schema()), pois::Context{}),
      std::invalid_argument);
}

TEST(LinearFeature, PredictIsColumnIndependentAndStateRoundTrips) {
  const Batch b = batch(2, 3, 100, 12.0, 7);
  pois::Rng rng(8);
  Eigen::VectorXd y =
      (b.observations.row(0).array().sin() + b.time_steps.transpose().array() * 0.01).transpose();
  auto v = make(2);
  pois::fit_in_one_block(v, b.observations, b.time_steps, y, rng);
  Eigen::VectorXd all(y.size());
  v.predict(b.observations, b.time_steps, all);
  for (Eigen::Index k = 0; k < y.size(); k += 37) {
    Eigen::VectorXd one(1);
    v.predict(b.observations.col(k), b.time_steps.segment(k, 1), one);
    EXPECT_EQ(one(0), all(k)) << k;
  }
  auto w = make(2);
  w.restore(v.state());
  Eigen::VectorXd restored(y.size());
  w.predict(b.observations, b.time_steps, restored);
  EXPECT_EQ(restored, all);
  // A later fit does not depend on anything but the batch either.
  const Batch next = batch(2, 1, 100, 12.0, 9);
  Eigen::VectorXd y2 = next.observations.row(1).transpose();
  pois::fit_in_one_block(v, next.observations, next.time_steps, y2, rng);
  pois::fit_in_one_block(w, next.observations, next.time_steps, y2, rng);
  EXPECT_EQ(v.state(), w.state());
}
