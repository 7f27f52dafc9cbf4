// The NLopt optimizer on the real P-POIS offline problem: the bound of a cart-pole batch
// collected by the hand-written baseline (tests/benchmarks/handwritten_ppois.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "handwritten_ppois.hpp"
#include "nlopt_optimizer.hpp"

namespace {

namespace hw = pois::handwritten;
using pois::Derivatives;
using pois::SurrogatePoint;
using pois::nlopt_plugin::NloptOptimizer;

// One batch of 100 cart-pole episodes at rho = 0 (mu 0, sigma 1), as pois::Surrogate.
class CartPoleBound : public pois::Surrogate {
 public:
  CartPoleBound() : bound_(100, 0.4) {
    std::size_t steps = 0;
    for (std::size_t i = 0; i < bound_.episodes(); ++i) {
      pois::Rng prng = pois::Rng::derive(11, 0, i, pois::Rng::parameters);
      double* th = bound_.thetas() + i * hw::weights;
      for (int j = 0; j < hw::weights; ++j) th[j] = prng.normal();
      pois::Rng erng = pois::Rng::derive(11, 0, i, pois::Rng::environment);
      bound_.returns()[i] = hw::rollout(th, erng, 500, steps);
    }
    bound_.begin(hw::Rho{});
  }
  std::size_t dimension() const override { return hw::dimension; }
  bool evaluate(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) override {
    hw::Rho r, g;
    for (int k = 0; k < hw::dimension; ++k) r[k] = x[k];
    hw::Bound::Parts parts;
    const auto v = bound_.evaluate(r, what == Derivatives::value_only ? nullptr : &g,
                                   what == Derivatives::value_gradient_and_parts ? &parts : nullptr);
    out.value = v.bound;
    out.estimate = v.estimate;
    out.divergence = v.d2;
    if (what != Derivatives::value_only)
      out.gradient = Eigen::Map<const Eigen::VectorXd>(g.data(), hw::dimension);
    if (what == Derivatives::value_gradient_and_parts) {
      out.estimate_gradient =
          Eigen::Map<const Eigen::VectorXd>(parts.estimate_gradient.data(), hw::dimension);
      out.divergence_gradient =
          Eigen::Map<const Eigen::VectorXd>(parts.divergence_gradient.data(), hw::dimension);
    }
    return std::isfinite(v.bound) && std::isfinite(v.d2);
  }
  // Natural gradient with the exact Fisher (1/sigma^2 for means, 2 for log sigmas).
  void direction(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& out) override {
    out.resize(g.size());
    for (int j = 0; j < hw::weights; ++j) {
      out[j] = std::exp(2.0 * x[hw::weights + j]) * g[j];
      out[hw::weights + j] = 0.5 * g[hw::weights + j];
    }
  }
  hw::Bound& bound() { return bound_; }

 private:
  hw::Bound bound_;
};

SurrogatePoint at(CartPoleBound& f, const Eigen::VectorXd& x) {
  SurrogatePoint p;
  f.evaluate(x, p, Derivatives::value_only);
  return p;
}

class OnCartPole : public ::testing::TestWithParam<const char*> {};

TEST_P(OnCartPole, BoundModeImprovesTheBound) {
  CartPoleBound f;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(hw::dimension);
  pois::Params p = pois::Params::defaults(NloptOptimizer::schema());
  p.set("algorithm", std::string(GetParam()));
  NloptOptimizer chosen(p, pois::Context{});
  const pois::PhaseResult r = chosen.optimize(f, x0, pois::PhaseLimits{});
  const SurrogatePoint start = at(f, x0), end = at(f, r.x);
  std::printf("%s bound: %s, L %.3f -> %.3f, J %.3f, d2 %.4f, %d evaluations\n", GetParam(), r.status.c_str(),
              start.value, end.value, end.estimate, end.divergence, r.evaluations);
  EXPECT_DOUBLE_EQ(end.value, r.value);
  EXPECT_GT(r.value, start.value + 1.0) << r.status;
}

INSTANTIATE_TEST_SUITE_P(Nlopt, OnCartPole,
                         ::testing::Values("lbfgs", "mma", "ccsaq", "slsqp", "cobyla", "bobyqa",
                                           "nelder-mead"),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (auto& ch : s)
                             if (ch == '-') ch = '_';
                           return s;
                         });

TEST(OnCartPole, GradientMethodsReachTheBoundOfTheHandWrittenLineSearch) {
  // The baseline's offline phase (natural gradient, parabolic line search) on the same
  // batch; NLopt's local maximisers of the same bound must do at least as well.
  CartPoleBound f;
  int evaluations = 0;
  const hw::Rho rho = hw::offline_phase(f.bound(), hw::Rho{}, 100, evaluations);
  const double line_search = f.bound().evaluate(rho, nullptr).bound;
  for (const char* a : {"lbfgs", "mma", "ccsaq", "slsqp"}) {
    pois::Params p = pois::Params::defaults(NloptOptimizer::schema());
    p.set("algorithm", std::string(a));
    NloptOptimizer opt(p, pois::Context{});
    const pois::PhaseResult r = opt.optimize(f, Eigen::VectorXd::Zero(hw::dimension), pois::PhaseLimits{});
    std::printf("%s %.4f vs line search %.4f (%d evaluations)\n", a, r.value, line_search, evaluations);
    EXPECT_GE(r.value, line_search - 1e-3) << a;
  }
}

class TrustRegionOnCartPole : public ::testing::TestWithParam<const char*> {};

TEST_P(TrustRegionOnCartPole, StaysInTheRegionAndImprovesTheEstimate) {
  CartPoleBound f;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(hw::dimension);
  pois::Params p = pois::Params::defaults(NloptOptimizer::schema());
  p.set("algorithm", std::string(GetParam()));
  p.set("mode", std::string("trust-region"));
  p.set("d_max", 1.5);
  NloptOptimizer opt(p, pois::Context{});
  const pois::PhaseResult r = opt.optimize(f, x0, pois::PhaseLimits{});
  const SurrogatePoint start = at(f, x0), end = at(f, r.x);
  std::printf("%s trust region: %s, J %.3f -> %.3f, d2 %.6f, %d evaluations%s\n", GetParam(),
              r.status.c_str(), start.estimate, end.estimate, end.divergence, r.evaluations,
              r.warnings.empty() ? "" : (" [" + r.warnings.front() + "]").c_str());
  EXPECT_LE(end.divergence, 1.5);
  EXPECT_GE(end.estimate, start.estimate);
  EXPECT_GT(end.estimate, start.estimate + 5.0) << r.status;
}

TEST(TrustRegionOnCartPole, SlsqpFromTheCentreStallsAndSaysSo) {
  // Without the warm start SLSQP linearises the stationary divergence at x0, jumps to
  // d2 ~ 1e12 and crawls back without ever re-entering the region.
  CartPoleBound f;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(hw::dimension);
  pois::Params p = pois::Params::defaults(NloptOptimizer::schema());
  p.set("algorithm", std::string("slsqp"));
  p.set("mode", std::string("trust-region"));
  p.set("d_max", 1.5);
  p.set("warm_start", false);
  NloptOptimizer opt(p, pois::Context{});
  const pois::PhaseResult r = opt.optimize(f, x0, pois::PhaseLimits{});
  EXPECT_EQ(r.x, x0);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("no feasible point improved"), std::string::npos) << r.warnings.back();
}

INSTANTIATE_TEST_SUITE_P(Nlopt, TrustRegionOnCartPole, ::testing::Values("mma", "ccsaq", "slsqp", "cobyla"));

}  // namespace
