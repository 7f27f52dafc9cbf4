// The policy-gradient estimators against the closed-form gradient on a 1-D LQG
// (s' = s + a, r = -0.9 (s^2 + a^2), s0 ~ U[-4, 4], H = 10, gamma 0.99): for a fixed policy,
// the mean of each estimator over many independent batches lies within its confidence
// interval around the exact gradient (finite differences of lqg_expected_return, exact up
// to rounding), and the optimal baseline has a lower measured variance than none.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>

#include "finite_difference.hpp"
#include "linear_controller.hpp"
#include "lqg_closed_form.hpp"
#include "pgpe.hpp"
#include "reinforce.hpp"
#include "toy_problems.hpp"

namespace {

constexpr int horizon = 10;
constexpr double gamma_ = 0.99;

pois::analytic_plugin::LqgModel model() {
  pois::analytic_plugin::LqgModel m;
  m.A = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.Q = Eigen::MatrixXd::Constant(1, 1, 0.9);
  m.R = Eigen::MatrixXd::Constant(1, 1, 0.9);
  m.W = Eigen::MatrixXd::Zero(1, 1);
  m.M0 = Eigen::MatrixXd::Constant(1, 1, 16.0 / 3.0);  // E[s0^2], s0 ~ U[-4, 4]
  return m;
}

double expected_return(double k, double sigma) {
  return pois::analytic_plugin::lqg_expected_return(model(), Eigen::MatrixXd::Constant(1, 1, k),
                                                    Eigen::MatrixXd::Constant(1, 1, sigma * sigma), horizon,
                                                    gamma_);
}

// One episode of a = k s + sigma eps into the batch (observations, actions, rewards).
void episode(double k, double sigma, pois::Rng& rng, pois::Batch& b, std::vector<double>& obs,
             std::vector<double>& act, std::vector<double>& rew) {
  double s = rng.uniform(-4.0, 4.0), ret = 0.0, discount = 1.0;
  for (int t = 0; t < horizon; ++t) {
    const double a = k * s + sigma * rng.normal();
    const double r = -0.9 * (s * s + a * a);
    obs.push_back(s);
    act.push_back(a);
    rew.push_back(r);
    ret += discount * r;
    discount *= gamma_;
    s = s + a;
  }
  b.offsets.push_back(b.offsets.back() + horizon);
  b.returns.conservativeResize(b.returns.size() + 1);
  b.returns(b.returns.size() - 1) = ret;
}

pois::Batch action_batch(double k, double sigma, int n, pois::Rng& rng) {
  pois::Batch b;
  b.offsets = {0};
  std::vector<double> obs, act, rew;
  for (int i = 0; i < n; ++i) episode(k, sigma, rng, b, obs, act, rew);
  const auto t = static_cast<Eigen::Index>(obs.size());
  b.observations = Eigen::Map<Eigen::MatrixXd>(obs.data(), 1, t);
  b.actions = Eigen::Map<Eigen::MatrixXd>(act.data(), 1, t);
  b.rewards = Eigen::Map<Eigen::VectorXd>(rew.data(), t);
  b.undiscounted_returns = b.returns;
  b.terminated.assign(static_cast<std::size_t>(n), 0);
  return b;
}

struct Moments {
  Eigen::VectorXd mean, variance;  // over batches, per component
};

Moments moments(const std::function<Eigen::VectorXd(int)>& estimate, int batches) {
  Eigen::VectorXd sum, sq;
  for (int m = 0; m < batches; ++m) {
    const Eigen::VectorXd g = estimate(m);
    if (m == 0) {
      sum.setZero(g.size());
      sq.setZero(g.size());
    }
    sum += g;
    sq += g.cwiseAbs2();
  }
  Moments r;
  r.mean = sum / batches;
  r.variance = (sq / batches - r.mean.cwiseAbs2()) * batches / (batches - 1.0);
  return r;
}

// |mean - exact| within 4 standard errors in every component (the draws are fixed by the
// seeds, so this is deterministic; a biased estimator misses by many standard errors).
void expect_within_ci(const Moments& m, const Eigen::VectorXd& exact, int batches) {
  for (Eigen::Index j = 0; j < exact.size(); ++j) {
    const double se = std::sqrt(m.variance(j) / batches);
    EXPECT_LT(std::abs(m.mean(j) - exact(j)), 4.0 * se)
        << "component " << j << ": mean " << m.mean(j) << ", exact " << exact(j) << ", s.e. " << se;
    // And the interval is narrow enough to mean something.
    EXPECT_LT(4.0 * se, 0.25 * exact.norm()) << "component " << j;
  }
}

class ActionEstimators : public ::testing::Test {
 protected:
  static constexpr double k = -0.4, sigma = 0.6;
  static constexpr int batches = 1000, n = 50;
  pois::gaussian_plugin::LinearPolicy policy{[] {
                                               pois::Params p = pois::testing::linear_policy_params(false);
                                               p.set("clip", 1e6);
                                               return p;
                                             }(),
                                             pois::testing::spaces(1, 1)};
  Eigen::VectorXd theta = Eigen::Vector2d(k, std::log(sigma));  // [K; log sigma]
  Eigen::VectorXd exact = pois::testing::central_difference(
      [](const Eigen::VectorXd& x) { return expected_return(x(0), std::exp(x(1))); },
      Eigen::Vector2d(k, std::log(sigma)), 1e-5);

  Moments run(pois::GradientEstimator e, pois::BaselineKind b) {
    pois::ReinforceSettings s;
    s.estimator = e;
    s.baseline = b;
    pois::PolicyGradientEstimator estimator(policy, s, gamma_);
    return moments(
        [&](int m) {
          pois::Rng rng = pois::Rng::derive(42, static_cast<std::uint64_t>(m), 0, 1);
          const pois::Batch batch = action_batch(k, sigma, n, rng);
          Eigen::VectorXd g;
          estimator.estimate(theta, batch, nullptr, g);
          return g;
        },
        batches);
  }
};

TEST_F(ActionEstimators, GpomdpMatchesTheClosedFormGradient) {
  ASSERT_GT(exact.norm(), 1.0);
  for (auto b : {pois::BaselineKind::none, pois::BaselineKind::mean, pois::BaselineKind::optimal}) {
    SCOPED_TRACE("baseline " + std::to_string(static_cast<int>(b)));
    expect_within_ci(run(pois::GradientEstimator::gpomdp, b), exact, batches);
  }
}

TEST_F(ActionEstimators, ReinforceMatchesTheClosedFormGradient) {
  for (auto b : {pois::BaselineKind::none, pois::BaselineKind::optimal}) {
    SCOPED_TRACE("baseline " + std::to_string(static_cast<int>(b)));
    expect_within_ci(run(pois::GradientEstimator::reinforce, b), exact, batches);
  }
}

TEST_F(ActionEstimators, OptimalBaselineHasLowerVarianceThanNone) {
  for (auto e : {pois::GradientEstimator::gpomdp, pois::GradientEstimator::reinforce}) {
    const Moments none = run(e, pois::BaselineKind::none);
    const Moments optimal = run(e, pois::BaselineKind::optimal);
    std::printf("estimator %d: variance none %s, optimal %s\n", static_cast<int>(e),
                (std::to_string(none.variance(0)) + " " + std::to_string(none.variance(1))).c_str(),
                (std::to_string(optimal.variance(0)) + " " + std::to_string(optimal.variance(1))).c_str());
    EXPECT_LT(optimal.variance.sum(), none.variance.sum());
    for (Eigen::Index j = 0; j < 2; ++j)
      EXPECT_LT(optimal.variance(j), none.variance(j)) << "component " << j;
  }
}

// E_{K ~ N(mu, s^2)}[J(K)] by Gauss-Hermite quadrature (Golub-Welsch): J is a polynomial of
// degree 2H + 2 in K, so 30 nodes are exact up to rounding.
double pgpe_objective(double mu, double s) {
  constexpr int nodes = 30;
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(nodes, nodes);
  for (int i = 1; i < nodes; ++i) jacobi(i, i - 1) = jacobi(i - 1, i) = std::sqrt(i / 2.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(jacobi);
  double sum = 0.0;
  for (int i = 0; i < nodes; ++i) {
    const double x = eig.eigenvalues()(i), w = eig.eigenvectors()(0, i) * eig.eigenvectors()(0, i);
    sum += w * expected_return(mu + std::sqrt(2.0) * s * x, 0.0);
  }
  return sum;
}

Moments pgpe_moments(const pois::PgpeSettings& settings, const Eigen::VectorXd& rho, int batches, int n) {
  const pois::gaussian_plugin::DiagonalGaussian nu = pois::testing::make_hyperpolicy(1);
  return moments(
      [&](int m) {
        pois::Rng rng = pois::Rng::derive(7, static_cast<std::uint64_t>(m), 0, 3);
        Eigen::MatrixXd thetas(1, n);
        Eigen::VectorXd returns(n), mean(1);
        nu.mean(rho, mean);
        for (int i = 0; i < n; ++i) {
          if (settings.symmetric && i % 2 == 1)
            thetas(0, i) = 2.0 * mean(0) - thetas(0, i - 1);
          else
            nu.sample(rho, rng, thetas.col(i));
          double s = rng.uniform(-4.0, 4.0), ret = 0.0, discount = 1.0;
          for (int t = 0; t < horizon; ++t, discount *= gamma_) {
            const double a = thetas(0, i) * s;
            ret += discount * -0.9 * (s * s + a * a);
            s += a;
          }
          returns(i) = ret;
        }
        Eigen::VectorXd g;
        pois::pgpe_gradient(nu, settings, rho, thetas, returns, g);
        return g;
      },
      batches);
}

TEST(PgpeEstimator, MatchesTheClosedFormGradientWithEveryBaseline) {
  const pois::gaussian_plugin::DiagonalGaussian nu = pois::testing::make_hyperpolicy(1);
  const Eigen::VectorXd rho = nu.initial_parameters(Eigen::VectorXd::Constant(1, -0.4));
  ASSERT_EQ(rho.size(), 2);  // [mu; log sigma]
  const Eigen::VectorXd at(Eigen::Vector2d(rho(0), std::log(0.1)));
  const Eigen::VectorXd exact = pois::testing::central_difference(
      [](const Eigen::VectorXd& x) { return pgpe_objective(x(0), std::exp(x(1))); }, at, 1e-5);
  ASSERT_GT(exact.norm(), 1.0);
  constexpr int batches = 1000;
  for (bool symmetric : {false, true})
    for (auto b : {pois::BaselineKind::none, pois::BaselineKind::mean, pois::BaselineKind::optimal}) {
      SCOPED_TRACE(std::string(symmetric ? "symmetric" : "plain") + ", baseline " +
                   std::to_string(static_cast<int>(b)));
      pois::PgpeSettings s;
      s.baseline = b;
      s.symmetric = symmetric;
      expect_within_ci(pgpe_moments(s, at, batches, 50), exact, batches);
    }
  pois::PgpeSettings none, optimal;
  none.baseline = pois::BaselineKind::none;
  const Moments a = pgpe_moments(none, at, batches, 50), c = pgpe_moments(optimal, at, batches, 50);
  EXPECT_LT(c.variance.sum(), a.variance.sum());
}

// One episode's return a million million times the others': the baselines of that episode
// (and of its antithetic pair) are still the others' sums to rounding, as a direct sum over
// the other episodes in long double gives them. A total minus the episode would keep only
// the rounding error of the large term (about 1e-4 here, against values near 1).
TEST(PgpeEstimator, LeaveOutBaselinesAreExactWithADominatingEpisode) {
  constexpr Eigen::Index p = 3, n = 12;
  pois::Rng rng(19);
  Eigen::MatrixXd scores(p, n);
  Eigen::VectorXd values(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    values(i) = rng.uniform(-1.0, 1.0);
    for (Eigen::Index j = 0; j < p; ++j) scores(j, i) = rng.normal();
  }
  values(5) = 1e12;
  for (Eigen::Index group : {1, 2})
    for (auto kind : {pois::BaselineKind::mean, pois::BaselineKind::optimal}) {
      SCOPED_TRACE("group " + std::to_string(group) + ", baseline " + std::to_string(static_cast<int>(kind)));
      Eigen::MatrixXd out;
      pois::leave_out_baselines(kind, scores, values, group, out);
      ASSERT_EQ(out.rows(), p);
      ASSERT_EQ(out.cols(), n);
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < p; ++j) {
          long double num = 0, den = 0, scale = 0;
          for (Eigen::Index k = 0; k < n; ++k) {
            if (k / group == i / group) continue;
            const long double w = kind == pois::BaselineKind::mean ? 1.0L : scores(j, k) * scores(j, k);
            num += w * values(k);
            den += w;
            scale += w * std::abs(values(k));
          }
          const double expected = static_cast<double>(num / den);
          EXPECT_NEAR(out(j, i), expected, 1e-14 * static_cast<double>(scale / den))
              << "episode " << i << ", component " << j;
        }
    }
}

}  // namespace
