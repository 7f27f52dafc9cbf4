// The NLopt optimizer on synthetic surrogates with known maximisers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <nlopt.hpp>

#include "nlopt_optimizer.hpp"

namespace {

using pois::Derivatives;
using pois::SurrogatePoint;
using pois::nlopt_plugin::NloptOptimizer;

pois::Params params_for(const std::string& algorithm, const std::string& mode = "bound") {
  pois::Params p = pois::Params::defaults(NloptOptimizer::schema());
  p.set("algorithm", algorithm);
  p.set("mode", mode);
  return p;
}

// L(x) = 3 - 1/2 (x - c)^T A (x - c), A = diag(a) + off-diagonal coupling; maximiser c.
// The estimate equals the value; the divergence is a harmless 1 + |x|^2 / 2.
class ConcaveQuadratic : public pois::Surrogate {
 public:
  ConcaveQuadratic() : c_(3), a_(3, 3) {
    c_ << 1.0, -0.5, 0.3;
    a_ << 2.0, 0.3, 0.0,  //
        0.3, 1.0, 0.2,    //
        0.0, 0.2, 1.5;
  }
  std::size_t dimension() const override { return 3; }
  bool evaluate(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) override {
    ++evaluations;
    const Eigen::VectorXd d = x - c_;
    out.value = 3.0 - 0.5 * d.dot(a_ * d);
    out.estimate = out.value;
    out.divergence = 1.0 + 0.5 * x.squaredNorm();
    if (what != Derivatives::value_only) out.gradient = -(a_ * d);
    if (what == Derivatives::value_gradient_and_parts) {
      out.estimate_gradient = out.gradient;
      out.divergence_gradient = x;
    }
    if (out.value > best_value) best_value = out.value;
    return true;
  }
  void direction(const Eigen::VectorXd&, const Eigen::VectorXd& g, Eigen::VectorXd& out) override { out = g; }
  const Eigen::VectorXd& maximiser() const { return c_; }

  int evaluations = 0;
  double best_value = -std::numeric_limits<double>::infinity();

 private:
  Eigen::VectorXd c_;
  Eigen::MatrixXd a_;
};

// The trust-region shape: J(x) = a^T x (linear), d2(x) = 1 + x^T B x with B diagonal,
// L = J - sqrt(d2). Maximiser of J under d2 <= d_max:
// x* = sqrt(r) B^{-1} a / sqrt(a^T B^{-1} a), r = d_max - 1.
class LinearEstimateQuadraticDivergence : public pois::Surrogate {
 public:
  LinearEstimateQuadraticDivergence() : a_(3), b_(3) {
    a_ << 1.0, -2.0, 0.5;
    b_ << 1.0, 4.0, 2.0;
  }
  std::size_t dimension() const override { return 3; }
  bool evaluate(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) override {
    out.estimate = a_.dot(x);
    out.divergence = 1.0 + x.dot(b_.cwiseProduct(x));
    out.value = out.estimate - std::sqrt(out.divergence);
    if (what != Derivatives::value_only) {
      out.divergence_gradient = 2.0 * b_.cwiseProduct(x);
      out.estimate_gradient = a_;
      out.gradient = a_ - out.divergence_gradient / (2.0 * std::sqrt(out.divergence));
    }
    return true;
  }
  void direction(const Eigen::VectorXd&, const Eigen::VectorXd& g, Eigen::VectorXd& out) override { out = g; }
  Eigen::VectorXd solution(double d_max) const {
    const Eigen::VectorXd binv_a = a_.cwiseQuotient(b_);
    return std::sqrt(d_max - 1.0) * binv_a / std::sqrt(a_.dot(binv_a));
  }
  double estimate(const Eigen::VectorXd& x) const { return a_.dot(x); }
  double divergence(const Eigen::VectorXd& x) const { return 1.0 + x.dot(b_.cwiseProduct(x)); }

 private:
  Eigen::VectorXd a_, b_;
};

// A quadratic that fails from its k-th evaluation on: by throwing, or by reporting NaN.
class FailingQuadratic : public ConcaveQuadratic {
 public:
  enum class Failure { exception, nan, roundoff };
  FailingQuadratic(int fail_at, Failure how) : fail_at_(fail_at), how_(how) {}
  bool evaluate(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) override {
    if (evaluations + 1 >= fail_at_) {
      ++evaluations;
      if (how_ == Failure::exception) throw std::runtime_error("synthetic surrogate failure");
      if (how_ == Failure::roundoff) throw nlopt::roundoff_limited();
      out.value = std::numeric_limits<double>::quiet_NaN();
      out.estimate = out.value;
      return false;
    }
    return ConcaveQuadratic::evaluate(x, out, what);
  }

 private:
  int fail_at_;
  Failure how_;
};

double value_at(const Eigen::VectorXd& x) {
  ConcaveQuadratic f;
  SurrogatePoint p;
  f.evaluate(x, p, Derivatives::value_only);
  return p.value;
}

const char* const all_algorithms[] = {"lbfgs", "mma", "ccsaq", "slsqp", "cobyla", "bobyqa", "nelder-mead"};

class EveryAlgorithm : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryAlgorithm, ReachesTheMaximiserOfAConcaveQuadratic) {
  pois::Params p = params_for(GetParam());
  p.set("max_evaluations", std::int64_t{2000});
  p.set("xtol_rel", 1e-10);
  p.set("ftol_rel", 0.0);
  p.set("ftol_abs", 1e-14);
  NloptOptimizer opt(p, pois::Context{});
  ConcaveQuadratic f;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
  const pois::PhaseResult r = opt.optimize(f, x0, pois::PhaseLimits{});
  ASSERT_EQ(r.x.size(), 3);
  EXPECT_LT((r.x - f.maximiser()).norm(), 1e-4) << GetParam() << " status " << r.status;
  EXPECT_NEAR(r.value, 3.0, 1e-7);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_GT(r.evaluations, 1);
  // The returned value is the best the optimizer saw, evaluated at the returned point.
  EXPECT_DOUBLE_EQ(r.value, f.best_value);
}

INSTANTIATE_TEST_SUITE_P(Nlopt, EveryAlgorithm, ::testing::ValuesIn(all_algorithms), [](const auto& info) {
  std::string s = info.param;
  for (auto& ch : s)
    if (ch == '-') ch = '_';
  return s;
});

class ConstrainedAlgorithm : public ::testing::TestWithParam<const char*> {};

TEST_P(ConstrainedAlgorithm, TrustRegionSolutionIsFeasibleAndNeverBelowTheStart) {
  pois::Params p = params_for(GetParam(), "trust-region");
  p.set("d_max", 1.2);
  p.set("max_evaluations", std::int64_t{1000});
  p.set("xtol_rel", 1e-10);
  p.set("ftol_abs", 1e-12);
  NloptOptimizer opt(p, pois::Context{});
  LinearEstimateQuadraticDivergence f;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
  const pois::PhaseResult r = opt.optimize(f, x0, pois::PhaseLimits{});
  EXPECT_LE(f.divergence(r.x), 1.2) << r.status;
  EXPECT_GE(f.estimate(r.x), f.estimate(x0));
  SurrogatePoint at;
  f.evaluate(r.x, at, Derivatives::value_only);
  EXPECT_DOUBLE_EQ(r.value, at.value);  // value is the bound at the returned point
}

TEST_P(ConstrainedAlgorithm, TrustRegionMatchesTheAnalyticSolution) {
  pois::Params p = params_for(GetParam(), "trust-region");
  p.set("d_max", 1.2);
  p.set("max_evaluations", std::int64_t{1000});
  p.set("xtol_rel", 1e-10);
  p.set("ftol_abs", 1e-12);
  p.set("initial_step", 0.05);
  NloptOptimizer opt(p, pois::Context{});
  LinearEstimateQuadraticDivergence f;
  const pois::PhaseResult r = opt.optimize(f, Eigen::VectorXd::Zero(3), pois::PhaseLimits{});
  const Eigen::VectorXd expected = f.solution(1.2);
  EXPECT_LT((r.x - expected).norm(), 1e-3 * expected.norm()) << GetParam() << " status " << r.status;
  EXPECT_NEAR(f.estimate(r.x), f.estimate(expected), 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Nlopt, ConstrainedAlgorithm, ::testing::Values("mma", "ccsaq", "slsqp", "cobyla"));

class UnconstrainedAlgorithm : public ::testing::TestWithParam<const char*> {};

TEST_P(UnconstrainedAlgorithm, IsRefusedInTrustRegionMode) {
  try {
    NloptOptimizer opt(params_for(GetParam(), "trust-region"), pois::Context{});
    FAIL() << GetParam() << " accepted in trust-region mode";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'algorithm'"), std::string::npos) << what;
    EXPECT_NE(what.find(GetParam()), std::string::npos) << what;
    for (const char* accepted : {"\"mma\"", "\"ccsaq\"", "\"slsqp\"", "\"cobyla\""})
      EXPECT_NE(what.find(accepted), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Nlopt, UnconstrainedAlgorithm, ::testing::Values("lbfgs", "bobyqa", "nelder-mead"),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (auto& ch : s)
                             if (ch == '-') ch = '_';
                           return s;
                         });

TEST(NloptOptimizer, ConstrainedAlgorithmsAreAcceptedInTrustRegionMode) {
  for (const char* a : {"mma", "ccsaq", "slsqp", "cobyla"})
    EXPECT_NO_THROW(NloptOptimizer(params_for(a, "trust-region"), pois::Context{})) << a;
}

TEST(NloptOptimizer, SchemaDefaultsPassTheirOwnChecks) {
  const pois::ParamSchema s = NloptOptimizer::schema();
  for (const auto& spec : s.specs()) {
    ASSERT_TRUE(spec.default_value) << spec.name;
    EXPECT_EQ(spec.check(*spec.default_value), "") << spec.name;
    EXPECT_FALSE(spec.description.empty()) << spec.name;
  }
  EXPECT_NE(s.find("algorithm")->check(std::string("newton")), "");
}

TEST(NloptOptimizer, RefusesAllTolerancesOff) {
  pois::Params p = params_for("mma");
  p.set("xtol_rel", 0.0);
  p.set("ftol_rel", 0.0);
  p.set("ftol_abs", 0.0);
  EXPECT_THROW(NloptOptimizer(p, pois::Context{}), std::invalid_argument);
}

TEST(NloptOptimizer, AThrowingSurrogateIsReportedAndTheBestPointKept) {
  for (const char* a : {"lbfgs", "mma", "cobyla", "nelder-mead"}) {
    NloptOptimizer opt(params_for(a), pois::Context{});
    FailingQuadratic f(6, FailingQuadratic::Failure::exception);
    const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
    pois::PhaseResult r;
    ASSERT_NO_THROW(r = opt.optimize(f, x0, pois::PhaseLimits{})) << a;
    EXPECT_NE(r.status.find("threw"), std::string::npos) << a << ": " << r.status;
    ASSERT_FALSE(r.warnings.empty()) << a;
    EXPECT_NE(r.warnings.front().find("synthetic surrogate failure"), std::string::npos)
        << r.warnings.front();
    // The best of the five good evaluations, which is better than x0 (L(x0) = 3 - 1.305).
    EXPECT_DOUBLE_EQ(r.value, f.best_value) << a;
    EXPECT_GE(r.value, value_at(x0));
    SurrogatePoint at;
    ConcaveQuadratic clean;
    clean.evaluate(r.x, at, Derivatives::value_only);
    EXPECT_DOUBLE_EQ(at.value, r.value) << a;
  }
}

TEST(NloptOptimizer, ANonFiniteSurrogateStopsWithTheBestPoint) {
  for (const char* a : {"lbfgs", "slsqp", "bobyqa"}) {
    NloptOptimizer opt(params_for(a), pois::Context{});
    FailingQuadratic f(5, FailingQuadratic::Failure::nan);
    const pois::PhaseResult r = opt.optimize(f, Eigen::VectorXd::Zero(3), pois::PhaseLimits{});
    EXPECT_NE(r.status.find("non-finite"), std::string::npos) << a << ": " << r.status;
    EXPECT_FALSE(r.warnings.empty());
    EXPECT_TRUE(r.x.allFinite());
    EXPECT_DOUBLE_EQ(r.value, f.best_value) << a;
  }
}

// NLopt 2.7.1 did not return roundoff_limited on any synthetic shape we tried, so the
// surrogate signals it the NLopt way (a callback throwing nlopt::roundoff_limited), which
// goes through the same reporting as NLopt's own result.
TEST(NloptOptimizer, RoundoffLimitedIsReportedWithTheBestPoint) {
  for (const char* a : {"slsqp", "mma", "cobyla"}) {
    for (const std::string mode : {"bound", "trust-region"}) {
      NloptOptimizer opt(params_for(a, mode), pois::Context{});
      FailingQuadratic f(3, FailingQuadratic::Failure::roundoff);
      const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
      pois::PhaseResult r;
      ASSERT_NO_THROW(r = opt.optimize(f, x0, pois::PhaseLimits{}));
      EXPECT_EQ(r.status, "roundoff limited") << a << " " << mode;
      ASSERT_EQ(r.warnings.size(), 1u);
      EXPECT_NE(r.warnings.front().find("roundoff limited"), std::string::npos);
      EXPECT_GE(r.value, value_at(x0)) << a << " " << mode;
      if (mode == "bound") {
        EXPECT_DOUBLE_EQ(r.value, f.best_value) << a;
      } else {
        EXPECT_LE(1.0 + 0.5 * r.x.squaredNorm(), 1.1) << a;
      }
    }
  }
}

TEST(NloptOptimizer, SlsqpEndingOnTheTrustRegionBoundaryIsFeasible) {
  // SLSQP converges to the boundary with d2 - d_max ~ +1e-13; without the margin the
  // solution would be discarded as infeasible and the phase would stay at x0.
  pois::Params p = params_for("slsqp", "trust-region");
  p.set("warm_start", false);
  NloptOptimizer opt(p, pois::Context{});
  LinearEstimateQuadraticDivergence f;
  const pois::PhaseResult r = opt.optimize(f, Eigen::VectorXd::Zero(3), pois::PhaseLimits{});
  EXPECT_LE(f.divergence(r.x), 1.1);
  EXPECT_GT(f.estimate(r.x), 0.99 * f.estimate(f.solution(1.1))) << r.status;
}

// Non-finite outside x[0] <= 0.5 (like d2 overflowing beyond sqrt(2) sigma): every method
// must terminate (COBYLA 2.7.1 loops forever when handed infinities) and stay inside.
class NonFiniteRegion : public ConcaveQuadratic {
 public:
  bool evaluate(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) override {
    if (x[0] > 0.5) {
      out.value = -std::numeric_limits<double>::infinity();
      out.divergence = std::numeric_limits<double>::infinity();
      return false;
    }
    return ConcaveQuadratic::evaluate(x, out, what);
  }
};

TEST_P(EveryAlgorithm, RejectsANonFiniteRegionAndTerminatesInside) {
  NloptOptimizer opt(params_for(GetParam()), pois::Context{});
  NonFiniteRegion f;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
  const pois::PhaseResult r = opt.optimize(f, x0, pois::PhaseLimits{});
  EXPECT_LE(r.x[0], 0.5);
  EXPECT_GT(r.value, value_at(x0)) << r.status;
  EXPECT_DOUBLE_EQ(r.value, f.best_value);
  bool reported = false;
  for (const auto& w : r.warnings) reported = reported || w.find("non-finite") != std::string::npos;
  EXPECT_TRUE(reported) << r.status;
}

TEST(NloptOptimizer, AFailureAtTheStartReturnsTheStart) {
  NloptOptimizer opt(params_for("mma"), pois::Context{});
  FailingQuadratic f(1, FailingQuadratic::Failure::exception);
  Eigen::VectorXd x0(3);
  x0 << 0.1, 0.2, 0.3;
  const pois::PhaseResult r = opt.optimize(f, x0, pois::PhaseLimits{});
  EXPECT_EQ(r.x, x0);
  EXPECT_FALSE(r.warnings.empty());
  EXPECT_NE(r.status.find("x0"), std::string::npos) << r.status;
}

TEST(NloptOptimizer, StationaryStartStaysWithoutCallingNlopt) {
  NloptOptimizer opt(params_for("lbfgs"), pois::Context{});
  ConcaveQuadratic f;
  const pois::PhaseResult r = opt.optimize(f, f.maximiser(), pois::PhaseLimits{});
  EXPECT_EQ(r.x, f.maximiser());
  EXPECT_EQ(f.evaluations, 1);
  EXPECT_EQ(r.status, "gradient below tolerance at x0");
}

TEST(NloptOptimizer, MaxEvaluationsIsHonoured) {
  pois::Params p = params_for("nelder-mead");
  p.set("max_evaluations", std::int64_t{7});
  NloptOptimizer opt(p, pois::Context{});
  ConcaveQuadratic f;
  const pois::PhaseResult r = opt.optimize(f, Eigen::VectorXd::Zero(3), pois::PhaseLimits{});
  EXPECT_EQ(r.status, "maxeval reached");
  EXPECT_LE(r.iterations, 7);
  EXPECT_GT(r.value, value_at(Eigen::VectorXd::Zero(3)));
}

}  // namespace
