// The offline loop: rollbacks on NaN, report fields, the optimizer path, refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "a_pois.hpp"
#include "fixed_step.hpp"
#include "kl_divergence.hpp"
#include "p_pois.hpp"
#include "parabolic_line_search.hpp"
#include "renyi_divergence.hpp"
#include "toy_problems.hpp"

namespace {

// Renyi D_2, but NaN wherever p is farther than `radius` from q in any entry.
class NanBeyondRadius final : public pois::Divergence {
 public:
  explicit NanBeyondRadius(double radius) : radius_(radius) {}
  std::string_view family() const override { return pois::diagonal_gaussian; }
  double order() const override { return 2.0; }
  void evaluate(const Eigen::Ref<const Eigen::MatrixXd>& p, const Eigen::Ref<const Eigen::MatrixXd>& q,
                Eigen::Ref<Eigen::VectorXd> values) const override {
    inner_.evaluate(p, q, values);
    poison(p, q, values);
  }
  void evaluate_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& p,
                              const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Eigen::VectorXd> values,
                              Eigen::Ref<Eigen::MatrixXd> grad) const override {
    inner_.evaluate_with_gradient(p, q, values, grad);
    poison(p, q, values);
  }

 private:
  void poison(const Eigen::Ref<const Eigen::MatrixXd>& p, const Eigen::Ref<const Eigen::MatrixXd>& q,
              Eigen::Ref<Eigen::VectorXd> values) const {
    for (Eigen::Index t = 0; t < p.cols(); ++t)
      if ((p.col(t) - q.col(t)).cwiseAbs().maxCoeff() > radius_)
        values(t) = std::numeric_limits<double>::quiet_NaN();
  }
  double radius_;
  pois::gaussian_plugin::RenyiDivergence inner_{2.0};
};

// Plain gradient ascent with a fixed step: a minimal pois::Optimizer.
class AscentOptimizer final : public pois::Optimizer {
 public:
  explicit AscentOptimizer(double step, bool sabotage = false) : step_(step), sabotage_(sabotage) {}
  pois::PhaseResult optimize(pois::Surrogate& f, const Eigen::VectorXd& x0,
                             const pois::PhaseLimits& limits) override {
    pois::PhaseResult r;
    r.x = x0;
    pois::SurrogatePoint p;
    for (int k = 0; k < limits.max_iterations; ++k) {
      ++r.evaluations;
      if (!f.evaluate(r.x, p, pois::Derivatives::value_gradient_and_parts)) break;
      r.value = p.value;
      r.x += step_ * p.gradient;
      ++r.iterations;
    }
    if (sabotage_) r.x = x0 + Eigen::VectorXd::Constant(x0.size(), 50.0);
    r.status = "done";
    return r;
  }

 private:
  double step_;
  bool sabotage_;
};

struct PProblem {
  pois::gaussian_plugin::DiagonalGaussian nu = pois::testing::make_hyperpolicy(2);
  Eigen::VectorXd rho0 = Eigen::VectorXd::Zero(4);
  pois::Batch batch;
  explicit PProblem(std::uint64_t seed) {
    pois::Rng rng(seed);
    batch = pois::testing::parameter_batch(
        nu, rho0, 50, [](const Eigen::VectorXd& t) { return 5.0 - (t.array() - 1.0).square().sum(); }, 0.05,
        rng);
  }
  pois::AlgorithmComponents components(pois::Divergence& d, pois::StepRule* rule,
                                       pois::Optimizer* opt = nullptr) {
    pois::AlgorithmComponents c;
    c.hyperpolicy = &nu;
    c.divergence = &d;
    c.step_rule = rule;
    c.optimizer = opt;
    c.initial_parameters = rho0;
    return c;
  }
};

TEST(OfflinePhase, ReportIsFilledAndTheBoundImproves) {
  PProblem pb(51);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  pois::linesearch_plugin::ParabolicLineSearch ls(2.0, 1e-4, 30);
  pois::PPois alg(pois::p_pois_defaults(), pb.components(d2, &ls));
  const pois::IterationReport r = alg.update(pb.batch);
  EXPECT_TRUE(std::isfinite(r.bound_start));
  EXPECT_GT(r.bound, r.bound_start);
  EXPECT_TRUE(std::isfinite(r.estimate));
  EXPECT_GT(r.divergence, 1.0);
  EXPECT_GT(r.ess, 1.0);
  EXPECT_LT(r.ess, 50.0);
  EXPECT_GT(r.gradient_norm, 0.0);
  EXPECT_GT(r.step_size, 0.0);
  EXPECT_GE(r.offline_iterations, 1);
  EXPECT_GT(r.evaluations, r.offline_iterations);
  // Trials where D_2 diverges (the line search expanding too far) count as rollbacks.
  EXPECT_GE(r.rollbacks, 0);
  EXPECT_LT(r.rollbacks, r.evaluations);
  EXPECT_GT((alg.parameters() - pb.rho0).norm(), 1e-3);
}

TEST(OfflinePhase, NanEverywhereRollsBackToTheBehaviouralPoint) {
  PProblem pb(52);
  NanBeyondRadius nan_div(0.0);
  pois::linesearch_plugin::ParabolicLineSearch ls(2.0, 1e-4, 30);
  pois::PPois alg(pois::p_pois_defaults(), pb.components(nan_div, &ls));
  const pois::IterationReport r = alg.update(pb.batch);
  EXPECT_EQ(alg.parameters(), pb.rho0);
  EXPECT_GT(r.rollbacks, 0);
  EXPECT_EQ(r.bound, r.bound_start);
  EXPECT_TRUE(std::isfinite(r.bound));
}

TEST(OfflinePhase, NanBeyondARadiusStopsAtTheLastGoodPoint) {
  PProblem pb(53);
  // Small fixed steps walk until one crosses into the NaN region; that one is refused.
  NanBeyondRadius nan_div(0.05);
  pois::linesearch_plugin::FixedStep step(0.01, true);
  pois::PoisSettings s = pois::p_pois_defaults();
  s.improvement_tolerance = 0.0;
  pois::PPois alg(s, pb.components(nan_div, &step));
  const pois::IterationReport r = alg.update(pb.batch);
  EXPECT_GT(r.rollbacks, 0);
  EXPECT_TRUE(alg.parameters().allFinite());
  EXPECT_GT((alg.parameters() - pb.rho0).cwiseAbs().maxCoeff(), 1e-4);  // it did move
  EXPECT_LE((alg.parameters() - pb.rho0).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_GT(r.bound, r.bound_start);
}

TEST(OfflinePhase, OptimizerPathAcceptsBetterAndRefusesWorse) {
  PProblem pb(54);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  AscentOptimizer good(0.02);
  pois::PPois alg(pois::p_pois_defaults(), pb.components(d2, nullptr, &good));
  const pois::IterationReport r = alg.update(pb.batch);
  EXPECT_GT(r.bound, r.bound_start);
  EXPECT_GE(r.offline_iterations, 1);
  EXPECT_NE(alg.parameters(), pb.rho0);

  AscentOptimizer bad(0.02, true);
  pois::PPois alg2(pois::p_pois_defaults(), pb.components(d2, nullptr, &bad));
  const pois::IterationReport r2 = alg2.update(pb.batch);
  EXPECT_EQ(alg2.parameters(), pb.rho0);
  EXPECT_EQ(r2.bound, r2.bound_start);
  EXPECT_FALSE(r2.events.empty());
}

TEST(OfflinePhase, D2BoundsRefuseOtherOrders) {
  PProblem pb(55);
  pois::gaussian_plugin::KlDivergence kl;
  pois::linesearch_plugin::ParabolicLineSearch ls(2.0, 1e-4, 30);
  pois::PoisSettings s = pois::p_pois_defaults();
  EXPECT_THROW(pois::PPois(s, pb.components(kl, &ls)), std::invalid_argument);
  s.bound = pois::BoundKind::std_d2;
  EXPECT_THROW(pois::PPois(s, pb.components(kl, &ls)), std::invalid_argument);
  s.bound = pois::BoundKind::max_ess;
  EXPECT_NO_THROW(pois::PPois(s, pb.components(kl, &ls)));

  auto policy = pois::testing::make_policy(2, 1);
  pois::AlgorithmComponents c;
  c.policy = &policy;
  c.divergence = &kl;
  c.step_rule = &ls;
  c.initial_parameters = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(pois::APois(pois::a_pois_defaults(), c), std::invalid_argument);
  // Both a step rule and an optimizer: refused.
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  AscentOptimizer opt(0.1);
  EXPECT_THROW(pois::PPois(pois::p_pois_defaults(), pb.components(d2, &ls, &opt)), std::invalid_argument);
}

}  // namespace
