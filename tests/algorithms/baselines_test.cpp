// The baselines' building blocks against hand computations: GAE and returns-to-go on short
// episodes, PPO's clipped objective and its gradient, TRPO's conjugate gradient against an
// explicitly formed Fisher matrix, its trust region and its rejected line search.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <pois/gaussian.hpp>

#include "finite_difference.hpp"
#include "kl_divergence.hpp"
#include "pois/algorithm.hpp"
#include "pois/algorithms/advantages.hpp"
#include "pois/algorithms/conjugate_gradient.hpp"
#include "pois/algorithms/fisher_vector_product.hpp"
#include "pois/algorithms/parallel_policy.hpp"
#include "ppo.hpp"
#include "test_critic.hpp"
#include "toy_problems.hpp"
#include "trpo.hpp"

namespace {

using pois::testing::central_difference;
using pois::testing::relative_error;

// Two episodes: rewards (1, 2, 3) then (4, 5).
pois::Batch two_episodes() {
  pois::Batch b;
  b.offsets = {0, 3, 5};
  b.rewards.resize(5);
  b.rewards << 1, 2, 3, 4, 5;
  b.observations = Eigen::MatrixXd::Zero(1, 5);
  b.actions = Eigen::MatrixXd::Zero(1, 5);
  return b;
}

TEST(Advantages, ReturnsToGoAndTimeStepsByHand) {
  const pois::Batch b = two_episodes();
  Eigen::VectorXd g, t;
  pois::returns_to_go(b, 0.5, g);
  // 1 + .5*2 + .25*3 = 2.75, 2 + .5*3 = 3.5, 3; 4 + .5*5 = 6.5, 5.
  Eigen::VectorXd expected(5);
  expected << 2.75, 3.5, 3.0, 6.5, 5.0;
  EXPECT_LT((g - expected).norm(), 1e-15);
  pois::episode_time_steps(b, t);
  Eigen::VectorXd steps(5);
  steps << 0, 1, 2, 0, 1;
  EXPECT_EQ(t, steps);
}

TEST(Advantages, GaeByHandOnAShortEpisode) {
  const pois::Batch b = two_episodes();
  Eigen::VectorXd v(5);
  v << 0.5, -1.0, 2.0, 1.5, 3.0;
  const double gamma = 0.9, lambda = 0.8;
  // delta_t = r_t + gamma V_{t+1} - V_t, V = 0 after each episode's last step.
  const double d0 = 1 + gamma * -1.0 - 0.5, d1 = 2 + gamma * 2.0 + 1.0, d2 = 3 - 2.0;
  const double d3 = 4 + gamma * 3.0 - 1.5, d4 = 5 - 3.0;
  const double gl = gamma * lambda;
  Eigen::VectorXd expected(5);
  expected << d0 + gl * d1 + gl * gl * d2, d1 + gl * d2, d2, d3 + gl * d4, d4;
  Eigen::VectorXd a;
  pois::generalized_advantages(b, v, gamma, lambda, a);
  EXPECT_LT((a - expected).norm(), 1e-13) << a.transpose() << "\n" << expected.transpose();
  // lambda = 1 is the Monte-Carlo return minus V; lambda = 0 the one-step TD error.
  Eigen::VectorXd g;
  pois::returns_to_go(b, gamma, g);
  pois::generalized_advantages(b, v, gamma, 1.0, a);
  EXPECT_LT((a - (g - v)).norm(), 1e-13);
  pois::generalized_advantages(b, v, gamma, 0.0, a);
  Eigen::VectorXd td(5);
  td << d0, d1, d2, d3, d4;
  EXPECT_LT((a - td).norm(), 1e-13);
}

// A distributed rank holding episode 1 only: the per-step quantities cover its columns and
// leave the others NaN (another rank's steps, which the sampler fills with NaN too).
TEST(Advantages, OnlyThisRanksEpisodes) {
  pois::Batch b = two_episodes();
  b.local_first = 1;
  b.local_last = 2;
  b.rewards.head(3).setConstant(std::nan(""));
  Eigen::VectorXd g, t, a;
  pois::returns_to_go(b, 0.5, g);
  pois::episode_time_steps(b, t);
  pois::generalized_advantages(b, Eigen::VectorXd::Zero(5), 0.5, 1.0, a);
  for (Eigen::Index c = 0; c < 3; ++c) {
    EXPECT_TRUE(std::isnan(g(c)) && std::isnan(t(c)) && std::isnan(a(c))) << "column " << c;
  }
  EXPECT_EQ(g.tail(2), Eigen::Vector2d(6.5, 5.0));
  EXPECT_EQ(t.tail(2), Eigen::Vector2d(0.0, 1.0));
  EXPECT_EQ(a.tail(2), g.tail(2));
}

// Standardisation by block sums: mean 0 and spread 1 over the batch, close to the plain
// formula (the sums' order differs), and a non-finite entry found wherever it is.
TEST(Advantages, StandardizedByBlockSums) {
  pois::Batch b;
  b.offsets = {0};
  for (int i = 0; i < 100; ++i) b.offsets.push_back(b.offsets.back() + 1 + static_cast<std::size_t>(i % 7));
  const auto t = static_cast<Eigen::Index>(b.timesteps());
  pois::Rng rng(4);
  Eigen::VectorXd x(t);
  for (Eigen::Index c = 0; c < t; ++c) x(c) = 3.0 + 2.0 * rng.normal();
  const double mean = x.mean(), sd = std::sqrt((x.array() - mean).square().mean());
  const Eigen::VectorXd plain = (x.array() - mean) / (sd + 1e-8);
  pois::BlockSums sums;
  sums.set_layout(b, nullptr);
  EXPECT_TRUE(pois::all_finite(sums, x));
  pois::standardize(sums, x);
  EXPECT_LT((x - plain).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(x.mean(), 0.0, 1e-12);
  x(t - 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(pois::all_finite(sums, x));
}

TEST(Ppo, ClippedObjectiveAndGradientByHand) {
  // One action dimension; four steps covering both signs of A, inside and outside the clip.
  const double clip = 0.2;
  Eigen::MatrixXd dist(2, 4), actions(1, 4);
  dist << 0.1, -0.3, 0.4, 0.0,  // means
      std::log(0.5), std::log(1.0), std::log(0.8), std::log(2.0);
  actions << 0.2, 0.5, -0.1, 1.0;
  Eigen::VectorXd adv(4);
  adv << 1.5, -2.0, 0.7, -0.4;
  // Old log-densities chosen so that the ratios are 1.1 (inside), 0.5 (clipped, A < 0),
  // 1.6 (clipped, A > 0) and 1.05 (inside).
  Eigen::VectorXd ratios(4), log_old(4);
  ratios << 1.1, 0.5, 1.6, 1.05;
  for (int c = 0; c < 4; ++c)
    log_old(c) =
        pois::gaussian::log_density(dist.col(c).data(), actions.col(c).data(), 1) - std::log(ratios(c));
  const double expected =
      (1.1 * 1.5 + std::min(0.5 * -2.0, 0.8 * -2.0) + std::min(1.6 * 0.7, 1.2 * 0.7) + 1.05 * -0.4) / 4.0;
  Eigen::MatrixXd upstream = Eigen::MatrixXd::Zero(2, 4);
  const double l = pois::clipped_objective(dist, actions, log_old, adv, clip, &upstream);
  EXPECT_NEAR(l, expected, 1e-12);
  // By hand: d/d mean = A r (a - mu) / sigma^2 / m, d/d log sigma = A r ((a - mu)^2 / sigma^2 - 1) / m on
  // the unclipped steps 0 and 3; zero on the clipped steps 1 and 2.
  for (int c : {0, 3}) {
    const double sigma = std::exp(dist(1, c)), z = (actions(0, c) - dist(0, c)) / sigma;
    EXPECT_NEAR(upstream(0, c), adv(c) * ratios(c) * z / sigma / 4.0, 1e-12);
    EXPECT_NEAR(upstream(1, c), adv(c) * ratios(c) * (z * z - 1.0) / 4.0, 1e-12);
  }
  EXPECT_EQ(upstream.col(1).norm(), 0.0);
  EXPECT_EQ(upstream.col(2).norm(), 0.0);
  // And against finite differences of the objective in every distribution parameter.
  const Eigen::Map<const Eigen::VectorXd> flat(dist.data(), dist.size());
  const Eigen::VectorXd fd = central_difference(
      [&](const Eigen::VectorXd& x) {
        const Eigen::MatrixXd d = Eigen::Map<const Eigen::MatrixXd>(x.data(), 2, 4);
        return pois::clipped_objective(d, actions, log_old, adv, clip, nullptr);
      },
      flat, 1e-7);
  EXPECT_LT(relative_error(Eigen::Map<const Eigen::VectorXd>(upstream.data(), upstream.size()), fd), 1e-6);
}

// A linear Gaussian policy over 3 observations and 2 actions (8 parameters) and a batch of
// 40 random states.
struct SmallPolicy {
  pois::gaussian_plugin::LinearPolicy policy = pois::testing::make_policy(3, 2);
  Eigen::VectorXd theta;
  Eigen::MatrixXd observations;
  SmallPolicy() {
    pois::Rng rng(7);
    theta.resize(static_cast<Eigen::Index>(policy.parameter_count()));
    for (Eigen::Index i = 0; i < theta.size(); ++i) theta(i) = 0.5 * rng.normal();
    observations.resize(3, 40);
    for (Eigen::Index i = 0; i < observations.size(); ++i) observations.data()[i] = rng.normal();
  }
};

// F formed explicitly, independently of the products: the Hessian at theta' = theta of the
// mean KL(pi_theta' || pi_theta) of the gaussian plugin's `kl`, by central differences of its
// gradient (the divergence's d/dp, back-propagated by the policy).
Eigen::MatrixXd explicit_fisher(SmallPolicy& s) {
  const pois::gaussian_plugin::KlDivergence kl(pois::Params{}, pois::Context{});
  const Eigen::Index p = s.theta.size(), t = s.observations.cols();
  Eigen::MatrixXd old_dist(4, t), dist(4, t), grad(4, t);
  s.policy.forward(s.theta, s.observations, old_dist);
  Eigen::VectorXd values(t);
  auto kl_gradient = [&](const Eigen::VectorXd& x) {
    s.policy.forward(x, s.observations, dist);
    kl.evaluate_with_gradient(dist, old_dist, values, grad);
    grad /= static_cast<double>(t);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
    s.policy.backward(x, s.observations, grad, g);
    return g;
  };
  Eigen::MatrixXd f(p, p);
  const double h = 1e-5;
  for (Eigen::Index j = 0; j < p; ++j) {
    Eigen::VectorXd up = s.theta, down = s.theta;
    up(j) += h;
    down(j) -= h;
    f.col(j) = (kl_gradient(up) - kl_gradient(down)) / (2 * h);
  }
  return 0.5 * (f + f.transpose());
}

TEST(Trpo, FisherProductsAndConjugateGradientMatchAnExplicitFisher) {
  SmallPolicy s;
  const Eigen::MatrixXd f = explicit_fisher(s);
  pois::ParallelPolicy parallel(s.policy);
  Eigen::MatrixXd dist(4, s.observations.cols());
  parallel.forward(s.theta, s.observations, dist);
  pois::GaussianFisherProduct fisher(parallel);
  fisher.prepare(s.theta, s.observations, dist);
  pois::Rng rng(3);
  Eigen::VectorXd v(s.theta.size()), fv;
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = rng.normal();
  fisher.product(v, 0.0, fv);
  EXPECT_LT(relative_error(fv, f * v), 1e-6) << (fv - f * v).transpose();
  fisher.product(v, 0.1, fv);
  EXPECT_LT(relative_error(fv, f * v + 0.1 * v), 1e-6);

  // CG with as many iterations as parameters solves F x = g to its tolerance.
  Eigen::VectorXd g(v.size()), x;
  for (Eigen::Index i = 0; i < g.size(); ++i) g(i) = rng.normal();
  const auto product = [&](const Eigen::VectorXd& in, Eigen::VectorXd& out) { fisher.product(in, 0.0, out); };
  const pois::ConjugateGradientResult r =
      pois::conjugate_gradient(product, g, static_cast<int>(g.size()) * 2, 1e-20, x);
  EXPECT_FALSE(r.breakdown);
  EXPECT_LT((f * x - g).norm() / g.norm(), 1e-6) << "residual " << r.residual;
  EXPECT_LT(relative_error(x, f.ldlt().solve(g)), 1e-5);
  // Fewer iterations leave a larger residual: the test can see an unconverged solve.
  Eigen::VectorXd x2;
  pois::conjugate_gradient(product, g, 2, 1e-20, x2);
  EXPECT_GT((f * x2 - g).norm() / g.norm(), 1e-3);
}

// A TRPO on a toy action batch (rewards -|a - K s|^2) with the test critic.
struct TrpoFixture {
  pois::gaussian_plugin::LinearPolicy policy = pois::testing::make_policy(2, 1);
  pois::gaussian_plugin::KlDivergence kl{pois::Params{}, pois::Context{}};
  pois::testing::LeastSquaresCritic critic{2};
  pois::AlgorithmComponents components(pois::Divergence& d) {
    pois::AlgorithmComponents c;
    c.policy = &policy;
    c.divergence = &d;
    c.value_function = &critic;
    pois::Rng init(1);
    c.initial_parameters = policy.initial_parameters(init);
    c.gamma = 0.99;
    return c;
  }
};

TEST(Trpo, EveryAcceptedStepStaysWithinMaxKl) {
  TrpoFixture fx;
  pois::TrpoSettings settings;
  pois::Trpo trpo(settings, fx.components(fx.kl));
  Eigen::MatrixXd gain(1, 2);
  gain << 1.5, -0.7;
  pois::Rng rng(11);
  int accepted = 0;
  for (int it = 0; it < 15; ++it) {
    const Eigen::VectorXd before = trpo.parameters();
    const pois::Batch b = pois::testing::action_batch(fx.policy, before, gain, 30, 10, rng);
    const pois::IterationReport r = trpo.update(b);
    const Eigen::VectorXd after = trpo.parameters();
    if (after != before) {
      ++accepted;
      // Recompute the mean KL(old || new) over the batch's states with the kl component.
      Eigen::MatrixXd p(2, b.observations.cols()), q(2, b.observations.cols());
      fx.policy.forward(before, b.observations, p);
      fx.policy.forward(after, b.observations, q);
      Eigen::VectorXd values(b.observations.cols());
      fx.kl.evaluate(p, q, values);
      EXPECT_LE(values.mean(), settings.max_kl * (1 + 1e-12)) << "iteration " << it;
      // Own columns: [surrogate, surrogate_start, kl, backtracks, cg_residual].
      ASSERT_EQ(r.columns.size(), 5u);
      EXPECT_NEAR(values.mean(), r.columns[2], 1e-12);
      EXPECT_GT(r.columns[0], r.columns[1]);
      EXPECT_TRUE(std::isnan(r.bound) && std::isnan(r.divergence) && std::isnan(r.estimate));
    }
  }
  EXPECT_GE(accepted, 10) << "TRPO hardly moved; the test would prove nothing";
  EXPECT_EQ(fx.critic.fits, 15);
}

// The gaussian plugin's KL scaled up a million times: no step can satisfy the trust region.
class InflatedKl final : public pois::Divergence {
 public:
  std::string_view family() const override { return pois::diagonal_gaussian; }
  double order() const override { return 1.0; }
  void evaluate(const Eigen::Ref<const Eigen::MatrixXd>& p, const Eigen::Ref<const Eigen::MatrixXd>& q,
                Eigen::Ref<Eigen::VectorXd> values) const override {
    kl_.evaluate(p, q, values);
    values *= 1e6;
  }
  void evaluate_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& p,
                              const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Eigen::VectorXd> values,
                              Eigen::Ref<Eigen::MatrixXd> grad) const override {
    kl_.evaluate_with_gradient(p, q, values, grad);
    values *= 1e6;
    grad *= 1e6;
  }

 private:
  pois::gaussian_plugin::KlDivergence kl_{pois::Params{}, pois::Context{}};
};

TEST(Trpo, ARejectedLineSearchLeavesThePolicyUnchanged) {
  TrpoFixture fx;
  InflatedKl strict;
  pois::TrpoSettings settings;
  pois::Trpo trpo(settings, fx.components(strict));
  Eigen::MatrixXd gain(1, 2);
  gain << 1.5, -0.7;
  pois::Rng rng(11);
  const Eigen::VectorXd before = trpo.parameters();
  const pois::Batch b = pois::testing::action_batch(fx.policy, before, gain, 30, 10, rng);
  const pois::IterationReport r = trpo.update(b);
  EXPECT_EQ(trpo.parameters(), before);
  EXPECT_EQ(r.step_size, 0.0);
  EXPECT_EQ(r.evaluations, 1 + settings.max_backtracks);
  ASSERT_FALSE(r.events.empty());
  EXPECT_NE(r.events.back().find("line search"), std::string::npos) << r.events.back();
  // The same batch with the true KL moves: the rejection came from the trust region.
  TrpoFixture fx2;
  pois::Trpo free(settings, fx2.components(fx2.kl));
  free.update(b);
  EXPECT_NE(free.parameters(), before);
}

TEST(Trpo, GradientOfTheSurrogateMatchesFiniteDifferences) {
  TrpoFixture fx;
  pois::Trpo trpo(pois::TrpoSettings{}, fx.components(fx.kl));
  Eigen::MatrixXd gain(1, 2);
  gain << 1.5, -0.7;
  pois::Rng rng(5);
  const pois::Batch b = pois::testing::action_batch(fx.policy, trpo.parameters(), gain, 20, 8, rng);
  Eigen::VectorXd adv(static_cast<Eigen::Index>(b.timesteps()));
  for (Eigen::Index i = 0; i < adv.size(); ++i) adv(i) = rng.normal();
  trpo.prepare(b, adv);
  const Eigen::VectorXd fd = central_difference([&](const Eigen::VectorXd& x) { return trpo.surrogate(x); },
                                                trpo.parameters(), 1e-6);
  EXPECT_LT(relative_error(trpo.gradient(), fd), 1e-6);
}

}  // namespace
