#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "lqg.hpp"
#include "lqg_closed_form.hpp"

namespace pois::analytic_plugin {
namespace {

Params lqg_params(std::int64_t n, std::vector<double> a, std::vector<double> b, std::vector<double> q,
                  std::vector<double> r, double noise_std, const std::string& init, double init_range) {
  Params p = Params::defaults(Lqg::schema());
  p.set("dimension", n);
  p.set("a", std::move(a));
  p.set("b", std::move(b));
  p.set("q", std::move(q));
  p.set("r", std::move(r));
  p.set("noise_std", noise_std);
  p.set("init_distribution", init);
  p.set("init_range", init_range);
  return p;
}

TEST(Lqg, RewardAndTransitionAtAHandComputedState) {
  Lqg task(lqg_params(2, {1.0, 0.5}, {1.0, 2.0}, {1.0, 2.0}, {0.5, 3.0}, 0.0, "uniform", 1.0));
  task.set_state({1.0, -2.0});
  const double action[2] = {0.5, 1.0};
  double obs[2];
  Rng rng(1);
  const Transition tr = task.step(action, rng, obs);
  // cost = 1 * 1 + 2 * 4 + 0.5 * 0.25 + 3 * 1; s' = (1 + 0.5, -1 + 2).
  EXPECT_DOUBLE_EQ(tr.reward, -12.125);
  EXPECT_FALSE(tr.terminal);
  EXPECT_DOUBLE_EQ(obs[0], 1.5);
  EXPECT_DOUBLE_EQ(obs[1], 1.0);
  // Actions are not clipped: a huge action enters the cost as it is.
  const double huge[2] = {100.0, 0.0};
  EXPECT_DOUBLE_EQ(task.step(huge, rng, obs).reward, -(1.5 * 1.5 + 2.0 + 0.5 * 1e4));
}

TEST(Lqg, ScalarParametersBroadcastAndBadLengthsAreRefused) {
  Lqg task(lqg_params(3, {0.9}, {2.0}, {1.0}, {0.1}, 0.0, "uniform", 1.0));
  const LqgModel m = task.model();
  EXPECT_TRUE(m.A.isApprox(0.9 * Eigen::MatrixXd::Identity(3, 3)));
  EXPECT_TRUE(m.B.isApprox(2.0 * Eigen::MatrixXd::Identity(3, 3)));
  EXPECT_NEAR(m.M0(0, 0), 1.0 / 3.0, 1e-15);
  EXPECT_THROW(Lqg(lqg_params(3, {0.9, 1.0}, {1.0}, {1.0}, {1.0}, 0.0, "uniform", 1.0)),
               std::invalid_argument);
}

// gamma = 1, A = B = 1, Q = R = q: P^2 = q (q + P), so P = q (1 + sqrt 5) / 2 and
// K = -P / (R + P) = -(sqrt 5 - 1) / 2.
TEST(Lqg, OptimalGainOfTheScalarUndiscountedProblem) {
  Lqg task(Params::defaults(Lqg::schema()));
  const LqgModel m = task.model();
  const Eigen::MatrixXd P = lqg_riccati(m, 1.0);
  EXPECT_NEAR(P(0, 0), 0.9 * (1.0 + std::sqrt(5.0)) / 2.0, 1e-12);
  EXPECT_NEAR(lqg_optimal_gain(m, 1.0)(0, 0), -(std::sqrt(5.0) - 1.0) / 2.0, 1e-12);
}

TEST(Lqg, UnstabilisableUndiscountedProblemIsReported) {
  Lqg task(lqg_params(1, {1.5}, {0.0}, {1.0}, {1.0}, 0.0, "uniform", 1.0));
  EXPECT_THROW(lqg_riccati(task.model(), 1.0), std::runtime_error);
}

TEST(Lqg, OneStepReturnIsTheExpectedFirstCost) {
  Lqg task(lqg_params(2, {1.0, 0.5}, {1.0, 2.0}, {1.0, 2.0}, {0.5, 3.0}, 0.3, "gaussian", 2.0));
  const LqgModel m = task.model();
  Eigen::MatrixXd K(2, 2), Sigma(2, 2);
  K << -0.5, 0.1, 0.2, -0.3;
  Sigma << 0.2, 0.05, 0.05, 0.1;
  // E[s^T Q s] = 4 (1 + 2); E[a^T R a] = tr(R (K M0 K^T + Sigma)).
  const double expected = -(4.0 * 3.0 + (m.R * (K * m.M0 * K.transpose() + Sigma)).trace());
  EXPECT_NEAR(lqg_expected_return(m, K, Sigma, 1, 0.9), expected, 1e-12);
  EXPECT_EQ(lqg_expected_return(m, K, Sigma, 0, 0.9), 0.0);
}

TEST(Lqg, DivergingClosedLoopGivesMinusInfinityNotNan) {
  Lqg task(lqg_params(2, {1.0}, {1.0}, {1.0}, {1.0}, 0.0, "uniform", 1.0));
  const Eigen::MatrixXd K = Eigen::MatrixXd::Identity(2, 2);  // s' = 2 s
  const double j = lqg_expected_return(task.model(), K, Eigen::MatrixXd::Zero(2, 2), 2000, 1.0);
  EXPECT_TRUE(std::isinf(j) && j < 0) << j;
  EXPECT_TRUE(std::isfinite(lqg_expected_return(task.model(), K, Eigen::MatrixXd::Zero(2, 2), 20, 1.0)));
}

struct MonteCarlo {
  double mean, standard_error;
};

// Episodes of the task itself under a = K s + L e, e ~ N(0, I), L L^T = Sigma.
MonteCarlo rollouts(Lqg& task, const Eigen::MatrixXd& K, const Eigen::MatrixXd& Sigma, int horizon,
                    double gamma, int episodes, std::uint64_t seed) {
  const auto n = static_cast<Eigen::Index>(task.dimension());
  const Eigen::MatrixXd L = Sigma.llt().matrixL();
  Eigen::VectorXd s(n), a(n), e(n);
  Rng env_rng(seed), policy_rng(seed + 1000);
  double sum = 0.0, sum_sq = 0.0;
  for (int ep = 0; ep < episodes; ++ep) {
    task.reset(env_rng, s.data());
    double ret = 0.0, discount = 1.0;
    for (int t = 0; t < horizon; ++t) {
      for (Eigen::Index i = 0; i < n; ++i) e[i] = policy_rng.normal();
      a = K * s + L * e;
      ret += discount * task.step(a.data(), env_rng, s.data()).reward;
      discount *= gamma;
    }
    sum += ret;
    sum_sq += ret * ret;
  }
  const double mean = sum / episodes;
  const double variance = (sum_sq - episodes * mean * mean) / (episodes - 1);
  return {mean, std::sqrt(variance / episodes)};
}

TEST(Lqg, ClosedFormReturnAgreesWithMonteCarloRollouts) {
  for (const char* init : {"uniform", "gaussian"}) {
    Lqg task(lqg_params(2, {1.05, 0.95}, {1.0, 0.5}, {1.0, 0.5}, {0.2, 0.4}, 0.3, init, 1.5));
    Eigen::MatrixXd K(2, 2), Sigma(2, 2);
    K << -0.6, 0.1, -0.05, -0.8;
    Sigma << 0.25, 0.05, 0.05, 0.09;
    const int horizon = 30;
    const double gamma = 0.95;
    const MonteCarlo mc = rollouts(task, K, Sigma, horizon, gamma, 4000, 11);
    const double exact = lqg_expected_return(task.model(), K, Sigma, horizon, gamma);
    EXPECT_NEAR(mc.mean, exact, 3.0 * mc.standard_error) << init << ": se " << mc.standard_error;
    // The comparison has power: leaving out the policy noise or the process noise moves
    // the closed form many standard errors away.
    LqgModel noiseless = task.model();
    noiseless.W.setZero();
    EXPECT_GT(
        std::abs(mc.mean - lqg_expected_return(task.model(), K, Eigen::MatrixXd::Zero(2, 2), horizon, gamma)),
        6.0 * mc.standard_error);
    EXPECT_GT(std::abs(mc.mean - lqg_expected_return(noiseless, K, Sigma, horizon, gamma)),
              6.0 * mc.standard_error);
  }
}

// A coupled model built directly (the closed forms take any matrices).
LqgModel coupled_model() {
  LqgModel m;
  m.A.resize(2, 2);
  m.A << 1.02, 0.2, -0.1, 0.97;
  m.B.resize(2, 2);
  m.B << 1.0, 0.0, 0.3, 0.6;
  m.Q = Eigen::Vector2d(1.0, 0.5).asDiagonal();
  m.R.resize(2, 2);
  m.R << 0.3, 0.05, 0.05, 0.2;
  m.W = 0.04 * Eigen::MatrixXd::Identity(2, 2);
  m.M0.resize(2, 2);
  m.M0 << 1.0, 0.3, 0.3, 2.0;
  return m;
}

TEST(Lqg, OptimalGainBeatsPerturbedGainsOverALongHorizon) {
  const double gamma = 0.99;
  const int horizon = 3000;  // gamma^H ~ 1e-13: the finite horizon is the infinite one
  Eigen::MatrixXd Sigma(2, 2);
  Sigma << 0.1, 0.0, 0.0, 0.05;
  const LqgModel models[] = {
      coupled_model(),
      Lqg(lqg_params(2, {1.05, 0.95}, {1.0, 0.5}, {1.0, 0.5}, {0.2, 0.4}, 0.3, "uniform", 1.5)).model()};
  for (const LqgModel& m : models) {
    const Eigen::MatrixXd K = lqg_optimal_gain(m, gamma);
    for (const Eigen::MatrixXd& S : {Eigen::MatrixXd(Eigen::MatrixXd::Zero(2, 2)), Sigma}) {
      const double best = lqg_expected_return(m, K, S, horizon, gamma);
      Rng rng(3);
      for (int trial = 0; trial < 40; ++trial) {
        Eigen::MatrixXd D(2, 2);
        for (Eigen::Index i = 0; i < D.size(); ++i) D(i) = rng.normal();
        D *= (trial % 2 ? 0.01 : 0.1) / D.norm();
        EXPECT_LT(lqg_expected_return(m, K + D, S, horizon, gamma), best) << "trial " << trial;
      }
    }
    // Deterministic K* attains the value -tr(P M0) - gamma / (1 - gamma) tr(P W).
    const Eigen::MatrixXd P = lqg_riccati(m, gamma);
    const double value = -(P * m.M0).trace() - gamma / (1.0 - gamma) * (P * m.W).trace();
    EXPECT_NEAR(lqg_expected_return(m, K, Eigen::MatrixXd::Zero(2, 2), horizon, gamma), value,
                1e-8 * std::abs(value));
  }
}

}  // namespace
}  // namespace pois::analytic_plugin
