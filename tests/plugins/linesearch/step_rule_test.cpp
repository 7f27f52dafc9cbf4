#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <pois/optimization.hpp>
#include <pois/rng.hpp>
#include <vector>

#include "adam_step.hpp"
#include "fixed_step.hpp"
#include "parabolic_line_search.hpp"

namespace {

using pois::linesearch_plugin::AdamStep;
using pois::linesearch_plugin::FixedStep;
using pois::linesearch_plugin::ParabolicLineSearch;

// A surrogate from a function and its gradient; records every evaluated point.
class FunctionSurrogate final : public pois::Surrogate {
 public:
  using Value = std::function<double(const Eigen::VectorXd&)>;
  using Gradient = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;
  FunctionSurrogate(std::size_t dim, Value f, Gradient g) : dim_(dim), f_(std::move(f)), g_(std::move(g)) {}
  std::size_t dimension() const override { return dim_; }
  bool evaluate(const Eigen::VectorXd& x, pois::SurrogatePoint& out, pois::Derivatives what) override {
    points.push_back(x);
    out.value = out.estimate = f_(x);
    if (what != pois::Derivatives::value_only) out.gradient = g_(x);
    return std::isfinite(out.value);
  }
  void direction(const Eigen::VectorXd&, const Eigen::VectorXd& g, Eigen::VectorXd& out) override { out = g; }
  pois::SurrogatePoint at(const Eigen::VectorXd& x) {
    pois::SurrogatePoint p;
    evaluate(x, p, pois::Derivatives::value_and_gradient);
    points.clear();
    return p;
  }
  std::vector<Eigen::VectorXd> points;

 private:
  std::size_t dim_;
  Value f_;
  Gradient g_;
};

// -0.5 (x - c)^T A (x - c) with A = B^T B + I.
struct Quadratic {
  Eigen::MatrixXd a;
  Eigen::VectorXd c;
  explicit Quadratic(pois::Rng& rng, Eigen::Index n) : a(n, n), c(n) {
    Eigen::MatrixXd b(n, n);
    for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = rng.normal();
    a = b.transpose() * b + Eigen::MatrixXd::Identity(n, n);
    for (Eigen::Index i = 0; i < n; ++i) c(i) = 3.0 * rng.normal();
  }
  FunctionSurrogate surrogate() const {
    return FunctionSurrogate(
        static_cast<std::size_t>(c.size()),
        [this](const Eigen::VectorXd& x) { return -0.5 * (x - c).dot(a * (x - c)); },
        [this](const Eigen::VectorXd& x) -> Eigen::VectorXd { return -a * (x - c); });
  }
};

TEST(ParabolicLineSearch, LandsOnTheMaximiserAlongTheDirection) {
  pois::Rng rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    Quadratic q(rng, 4);
    // Scale the problem so both branches (expansion and vertex) are exercised.
    q.a *= std::pow(10.0, rng.uniform(-2.0, 1.0));
    FunctionSurrogate f = q.surrogate();
    const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4);
    const pois::SurrogatePoint p0 = f.at(x0);
    const Eigen::VectorXd n = p0.gradient;
    const double b = p0.gradient.dot(n);
    const double best_alpha = b / n.dot(q.a * n);
    ParabolicLineSearch ls(2.0, 1e-4, 30);
    const pois::StepResult r = ls.step(f, pois::StepRequest{x0, p0, n, b});
    EXPECT_NEAR(r.step_size, best_alpha, 1e-9 * best_alpha) << "trial " << trial;
    EXPECT_LT((r.x - (x0 + best_alpha * n)).norm(), 1e-9 * (1.0 + r.x.norm()));
    EXPECT_GT(r.value, p0.value);
    EXPECT_EQ(r.evaluations, static_cast<int>(f.points.size()));
  }
}

TEST(ParabolicLineSearch, ExpandsByEtaOnALinearFunction) {
  Eigen::VectorXd slope(3);
  slope << 1.0, -2.0, 0.5;
  for (double eta : {2.0, 3.0}) {
    FunctionSurrogate f(
        3, [&](const Eigen::VectorXd& x) { return slope.dot(x); },
        [&](const Eigen::VectorXd&) -> Eigen::VectorXd { return slope; });
    const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(3, 0.1);
    const pois::SurrogatePoint p0 = f.at(x0);
    const double b = slope.squaredNorm();
    ParabolicLineSearch ls(eta, 1e-4, 6);
    const pois::StepResult r = ls.step(f, pois::StepRequest{x0, p0, slope, b});
    ASSERT_EQ(f.points.size(), 6u);
    for (std::size_t k = 0; k < f.points.size(); ++k) {
      const double alpha = (f.points[k] - x0).norm() / slope.norm();
      EXPECT_NEAR(alpha, std::pow(eta, static_cast<double>(k)) / b, 1e-12 * alpha);
    }
    EXPECT_NEAR(r.step_size, std::pow(eta, 5.0) / b, 1e-12);
  }
}

TEST(ParabolicLineSearch, NeverWorseThanItsStart) {
  // A direction of descent (the caller claims a positive slope): every trial is worse.
  pois::Rng rng(22);
  Quadratic q(rng, 3);
  FunctionSurrogate f = q.surrogate();
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
  const pois::SurrogatePoint p0 = f.at(x0);
  const Eigen::VectorXd n = -p0.gradient;
  ParabolicLineSearch ls(2.0, 1e-4, 30);
  const pois::StepResult r = ls.step(f, pois::StepRequest{x0, p0, n, p0.gradient.squaredNorm()});
  EXPECT_EQ(r.x, x0);
  EXPECT_EQ(r.value, p0.value);
  EXPECT_EQ(r.step_size, 0.0);
  EXPECT_GE(r.evaluations, 1);

  // A surrogate that is NaN everywhere but at x0.
  FunctionSurrogate nan(
      3, [&](const Eigen::VectorXd& x) { return x == x0 ? 0.0 : std::numeric_limits<double>::quiet_NaN(); },
      [](const Eigen::VectorXd&) -> Eigen::VectorXd { return Eigen::VectorXd::Ones(3); });
  const pois::SurrogatePoint n0 = nan.at(x0);
  const pois::StepResult rn = ls.step(nan, pois::StepRequest{x0, n0, n0.gradient, 3.0});
  EXPECT_EQ(rn.x, x0);
  EXPECT_EQ(rn.value, 0.0);
}

TEST(ParabolicLineSearch, RecoversFromAnOvershootingFirstStep) {
  // Steep quadratic: the first trial (eps = 1) is worse than x0, the vertex step is better.
  Eigen::VectorXd c(1);
  c << 1.0;
  FunctionSurrogate f(
      1, [&](const Eigen::VectorXd& x) { return -50.0 * (x - c).squaredNorm(); },
      [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return -100.0 * (x - c); });
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(1);
  const pois::SurrogatePoint p0 = f.at(x0);
  ParabolicLineSearch ls(2.0, 1e-4, 30);
  const pois::StepResult r = ls.step(f, pois::StepRequest{x0, p0, p0.gradient, p0.gradient.squaredNorm()});
  EXPECT_NEAR(r.x(0), 1.0, 1e-9);
  EXPECT_NEAR(r.value, 0.0, 1e-9);
}

TEST(FixedStep, StepsOrStaysWhenWorse) {
  pois::Rng rng(23);
  Quadratic q(rng, 2);
  FunctionSurrogate f = q.surrogate();
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2);
  const pois::SurrogatePoint p0 = f.at(x0);
  const double b = p0.gradient.squaredNorm();
  FixedStep small(1e-3, false);
  const pois::StepResult r = small.step(f, pois::StepRequest{x0, p0, p0.gradient, b});
  EXPECT_LT((r.x - (x0 + 1e-3 * p0.gradient)).norm(), 1e-15);
  EXPECT_GT(r.value, p0.value);
  FixedStep normalised(0.01, true);
  const pois::StepResult rn = normalised.step(f, pois::StepRequest{x0, p0, p0.gradient, b});
  EXPECT_NEAR((rn.x - x0).norm(), 0.01, 1e-15);
  FixedStep huge(1e6, false);
  const pois::StepResult rh = huge.step(f, pois::StepRequest{x0, p0, p0.gradient, b});
  EXPECT_EQ(rh.x, x0);
  EXPECT_EQ(rh.step_size, 0.0);
}

TEST(AdamStep, ImprovesNeverWorsensAndResetsPerPhase) {
  pois::Rng rng(24);
  Quadratic q(rng, 3);
  FunctionSurrogate f = q.surrogate();
  AdamStep adam(0.05, 0.9, 0.999, 1e-8);
  auto run = [&](int steps) {
    adam.begin_phase(3);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
    for (int k = 0; k < steps; ++k) {
      const pois::SurrogatePoint p = f.at(x);
      const pois::StepResult r = adam.step(f, pois::StepRequest{x, p, p.gradient, p.gradient.squaredNorm()});
      EXPECT_GE(r.value, p.value);
      x = r.x;
    }
    return x;
  };
  const Eigen::VectorXd first = run(200);
  EXPECT_LT((first - q.c).norm(), 0.5 * q.c.norm());
  const Eigen::VectorXd again = run(200);
  EXPECT_EQ(first, again);  // begin_phase reset the moments
  // First Adam step moves every coordinate by about the learning rate.
  adam.begin_phase(3);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
  const pois::SurrogatePoint p0 = f.at(x0);
  const pois::StepResult r = adam.step(f, pois::StepRequest{x0, p0, p0.gradient, p0.gradient.squaredNorm()});
  ASSERT_GT(r.value, p0.value);
  EXPECT_NEAR(r.x.cwiseAbs().maxCoeff(), 0.05, 1e-6);
}

}  // namespace
