// The SDK examples loaded as the host loads them: every gradient against central finite
// differences, the full-covariance Renyi divergence against the diagonal one where both
// apply, lanes independent, and the step rule and optimizer never worse than their start
// and inside their limits.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include <pois/value_function_fit.hpp>
#include "core/errors.hpp"
#include "registry/guarded.hpp"
#include "registry/registry.hpp"

namespace {

using pois::Params;

std::shared_ptr<pois::PluginLibrary> example(const std::string& name) {
  return pois::PluginLibrary::load(std::string(POIS_EXAMPLE_PLUGIN_DIR) + "/pois-example-" + name + ".so");
}

template <class T>
std::shared_ptr<T> make(const std::shared_ptr<pois::PluginLibrary>& lib, const std::string& component,
                        const pois::Context& context, Params params = {}) {
  const pois::ComponentInfo& info = *lib->find(component);
  Params p = Params::defaults(info.schema);
  for (const auto& [k, v] : params.values()) p.set(k, v);
  return std::static_pointer_cast<T>(
      pois::guard_component(info.kind, lib->create(info, p, context), "example/" + component));
}

// Central differences of f at x, entry by entry.
template <class F>
Eigen::VectorXd numeric_gradient(F f, Eigen::VectorXd x, double h = 1e-6) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double keep = x(j);
    x(j) = keep + h;
    const double up = f(x);
    x(j) = keep - h;
    const double down = f(x);
    x(j) = keep;
    g(j) = (up - down) / (2 * h);
  }
  return g;
}

// A rho of the full-gaussian family over d dimensions with correlations.
Eigen::VectorXd full_rho(Eigen::Index d, double shift) {
  Eigen::VectorXd rho(d + d * (d + 1) / 2);
  for (Eigen::Index j = 0; j < rho.size(); ++j) rho(j) = 0.3 * std::sin(1.7 * static_cast<double>(j) + shift);
  return rho;
}

TEST(Examples, FullGaussianLogDensityGradientMatchesFiniteDifferences) {
  auto lib = example("full-gaussian");
  pois::Context c;
  c.parameter_dim = 3;
  auto nu = make<pois::ParameterDistribution>(lib, "full-gaussian", c);
  ASSERT_EQ(nu->parameter_count(), 9u);
  const Eigen::VectorXd rho = full_rho(3, 0.2);
  Eigen::MatrixXd thetas(3, 4);
  pois::Rng rng(3);
  for (Eigen::Index i = 0; i < 4; ++i) nu->sample(rho, rng, thetas.col(i));
  Eigen::VectorXd coefficients(4);
  coefficients << 0.5, -1.0, 2.0, 0.25;
  Eigen::VectorXd analytic = Eigen::VectorXd::Zero(9);
  nu->log_density_gradient(rho, thetas, coefficients, analytic);
  const auto weighted = [&](const Eigen::VectorXd& r) {
    Eigen::VectorXd out(4);
    nu->log_density(r, thetas, out);
    return coefficients.dot(out);
  };
  EXPECT_LT((analytic - numeric_gradient(weighted, rho)).norm(), 1e-6 * (1 + analytic.norm())) << analytic;
}

TEST(Examples, FullGaussianWithDiagonalFactorIsTheDiagonalGaussian) {
  auto lib = example("full-gaussian");
  auto gaussian = pois::Registry().load("gaussian");
  pois::Context c;
  c.parameter_dim = 2;
  auto full = make<pois::ParameterDistribution>(lib, "full-gaussian", c);
  auto diagonal = make<pois::ParameterDistribution>(gaussian, "diagonal-gaussian", c);
  Eigen::VectorXd rho_full(5), rho_diag(4);
  rho_full << 0.1, -0.2, std::log(0.5), 0.0, std::log(2.0);  // mu, log L11, L21, log L22
  rho_diag << 0.1, -0.2, std::log(0.5), std::log(2.0);
  Eigen::MatrixXd thetas(2, 3);
  thetas << 0.3, -1.0, 2.0, 0.5, 0.0, -3.0;
  Eigen::VectorXd a(3), b(3);
  full->log_density(rho_full, thetas, a);
  diagonal->log_density(rho_diag, thetas, b);
  EXPECT_LT((a - b).norm(), 1e-12);

  // And so is the divergence, against the gaussian plugin's renyi.
  auto full_renyi = make<pois::Divergence>(lib, "full-renyi", {});
  auto renyi = make<pois::Divergence>(gaussian, "renyi", {});
  Eigen::VectorXd q_full(5), q_diag(4);
  q_full << -0.3, 0.4, std::log(0.7), 0.0, std::log(1.5);
  q_diag << -0.3, 0.4, std::log(0.7), std::log(1.5);
  Eigen::VectorXd d_full(1), d_diag(1);
  full_renyi->evaluate(rho_full, q_full, d_full);
  renyi->evaluate(rho_diag, q_diag, d_diag);
  EXPECT_NEAR(d_full(0), d_diag(0), 1e-12);
}

TEST(Examples, FullRenyiGradientMatchesFiniteDifferencesAndOverflowsToInfinity) {
  auto lib = example("full-gaussian");
  auto div = make<pois::Divergence>(lib, "full-renyi", {});
  EXPECT_EQ(div->family(), "full-gaussian");
  EXPECT_EQ(div->order(), 2.0);
  // Columns: correlated P near Q; Q itself (D = 0).
  Eigen::MatrixXd p(9, 2), q(9, 2);
  q.col(0) = full_rho(3, 1.1);
  q.col(0).tail(6) *= 0.2;
  p.col(0) = q.col(0) + 0.3 * full_rho(3, 0.2);
  q.col(1) = q.col(0);
  p.col(1) = q.col(0);
  Eigen::VectorXd values(2);
  Eigen::MatrixXd grad(9, 2);
  div->evaluate_with_gradient(p, q, values, grad);
  EXPECT_NEAR(values(1), 0.0, 1e-12);
  EXPECT_LT(grad.col(1).norm(), 1e-10);
  const auto value_at = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd v(1);
    div->evaluate(x, q.col(0), v);
    return v(0);
  };
  const Eigen::VectorXd numeric = numeric_gradient(value_at, p.col(0));
  EXPECT_LT((grad.col(0) - numeric).norm(), 1e-6 * (1 + numeric.norm())) << grad.col(0) << "\n" << numeric;
  Eigen::VectorXd plain(2);
  div->evaluate(p, q, plain);
  EXPECT_EQ(plain, values);
  // 2 S_q - S_p is not positive definite when P is much wider than Q: +inf, never NaN.
  Eigen::VectorXd wide = q.col(0);
  wide(3) += 3.0;  // log L11 of P
  div->evaluate(wide, q.col(0), plain.head(1));
  EXPECT_EQ(plain(0), std::numeric_limits<double>::infinity());
}

TEST(Examples, TanhPolicyBackwardMatchesFiniteDifferencesAndColumnsAreIndependent) {
  auto lib = example("tanh-policy");
  pois::Context c;
  c.observation_space = pois::Box::unbounded(3);
  c.action_space = pois::Box::unbounded(2);
  Params p;
  p.set("bias", true);
  auto policy = make<pois::ActionPolicy>(lib, "tanh-policy", c, p);
  ASSERT_EQ(policy->parameter_count(), 2u * 3u + 2u + 2u);
  Eigen::VectorXd theta(10);
  for (Eigen::Index j = 0; j < 10; ++j) theta(j) = 0.4 * std::cos(static_cast<double>(j));
  Eigen::MatrixXd obs(3, 5), upstream(4, 5);
  for (Eigen::Index j = 0; j < obs.size(); ++j) obs(j) = std::sin(0.7 * static_cast<double>(j));
  for (Eigen::Index j = 0; j < upstream.size(); ++j) upstream(j) = std::cos(1.3 * static_cast<double>(j));
  Eigen::VectorXd analytic = Eigen::VectorXd::Zero(10);
  policy->backward(theta, obs, upstream, analytic);
  const auto projected = [&](const Eigen::VectorXd& x) {
    Eigen::MatrixXd dist(4, 5);
    policy->forward(x, obs, dist);
    return (dist.array() * upstream.array()).sum();
  };
  EXPECT_LT((analytic - numeric_gradient(projected, theta)).norm(), 1e-7 * (1 + analytic.norm()));
  // The mean stays within [-limit, limit] (tanh rounds to 1 far out); a column's result does not depend on
  // the others.
  Eigen::MatrixXd all(4, 5), one(4, 1);
  policy->forward(theta * 50.0, obs, all);
  EXPECT_LE(all.topRows(2).cwiseAbs().maxCoeff(), 3.0);
  for (Eigen::Index t = 0; t < 5; ++t) {
    policy->forward(theta * 50.0, obs.col(t), one);
    EXPECT_EQ(one.col(0), all.col(t)) << t;
  }
}

TEST(Examples, RbfControllerColumnsAreIndependentAndInstancesAgree) {
  auto lib = example("rbf-controller");
  pois::Context c;
  c.observation_space = pois::Box{Eigen::Vector2d(-1.2, -0.07), Eigen::Vector2d(0.6, 0.07)};
  c.action_space = pois::Box::symmetric(1, 1.0);
  auto first = make<pois::Controller>(lib, "rbf-controller", c);
  auto second = make<pois::Controller>(lib, "rbf-controller", c);
  const auto n = static_cast<Eigen::Index>(first->parameter_count());
  ASSERT_EQ(n, 17);
  Eigen::MatrixXd params(n, 4), obs(2, 4), a(1, 4), b(1, 4), one(1, 1);
  for (Eigen::Index j = 0; j < params.size(); ++j) params(j) = std::sin(0.37 * static_cast<double>(j));
  obs << -1.0, -0.5, 0.0, 0.5, -0.05, 0.0, 0.03, 0.07;
  first->act(params, obs, a);
  second->act(params, obs, b);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(a.allFinite());
  for (Eigen::Index k = 0; k < 4; ++k) {
    first->act(params.col(k), obs.col(k), one);
    EXPECT_EQ(one(0, 0), a(0, k)) << k;
  }
}

// L(x) = -|x - target|^2 / 2 with a plain direction: a smooth test surrogate.
class Quadratic final : public pois::Surrogate {
 public:
  explicit Quadratic(Eigen::VectorXd target) : target_(std::move(target)) {}
  std::size_t dimension() const override { return static_cast<std::size_t>(target_.size()); }
  bool evaluate(const Eigen::VectorXd& x, pois::SurrogatePoint& out, pois::Derivatives what) override {
    ++evaluations;
    out.value = out.estimate = -0.5 * (x - target_).squaredNorm();
    out.divergence = 1.0;
    if (what != pois::Derivatives::value_only) out.gradient = target_ - x;
    return true;
  }
  void direction(const Eigen::VectorXd&, const Eigen::VectorXd& g, Eigen::VectorXd& out) override { out = g; }
  int evaluations = 0;

 private:
  Eigen::VectorXd target_;
};

TEST(Examples, ArmijoStepSizesItsFirstTrialInTheMetricAndNeverGetsWorse) {
  auto lib = example("armijo-step");
  Params p;
  p.set("distance", 0.5);
  auto rule = make<pois::StepRule>(lib, "armijo", {}, p);
  for (const double scale : {1.0, 10.0, 100.0}) {
    Quadratic f(Eigen::VectorXd::Constant(3, scale));
    const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
    pois::SurrogatePoint at;
    f.evaluate(x0, at, pois::Derivatives::value_and_gradient);
    const double slope = at.gradient.squaredNorm();
    const pois::StepResult r = rule->step(f, pois::StepRequest{x0, at, at.gradient, slope});
    EXPECT_GE(r.value, at.value) << scale;
    EXPECT_LE(r.evaluations, 20);
    // The first trial moves 0.5 in the metric; where that gains enough it is the step.
    EXPECT_NEAR(r.step_size * std::sqrt(slope), 0.5, 1e-12) << scale;
    EXPECT_GT(r.value, at.value) << scale;
  }
  // Too long a first trial is shortened until it gains enough.
  Params far;
  far.set("distance", 100.0);
  auto long_rule = make<pois::StepRule>(lib, "armijo", {}, far);
  Quadratic f(Eigen::VectorXd::Constant(2, 1.0));
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2);
  pois::SurrogatePoint at;
  f.evaluate(x0, at, pois::Derivatives::value_and_gradient);
  const pois::StepResult r =
      long_rule->step(f, pois::StepRequest{x0, at, at.gradient, at.gradient.squaredNorm()});
  EXPECT_GT(r.value, at.value);
  EXPECT_GT(r.evaluations, 1);
}

TEST(Examples, ProjectedAdamStaysInItsBoxAndWithinItsIterations) {
  auto lib = example("projected-adam");
  Params p;
  p.set("radius", 0.25);
  p.set("learning_rate", 0.1);
  auto opt = make<pois::Optimizer>(lib, "projected-adam", {}, p);
  Quadratic f(Eigen::VectorXd::Constant(3, 2.0));
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
  pois::PhaseLimits limits;
  limits.max_iterations = 40;
  const pois::PhaseResult r = opt->optimize(f, x0, limits);
  EXPECT_LE(r.iterations, 40);
  EXPECT_EQ(r.evaluations, f.evaluations);
  EXPECT_LE((r.x - x0).cwiseAbs().maxCoeff(), 0.25 + 1e-15);
  EXPECT_GT(r.value, -0.5 * 12.0);  // better than x0
  // The box's corner towards the target is the constrained optimum.
  EXPECT_LT((r.x - Eigen::VectorXd::Constant(3, 0.25)).norm(), 1e-9) << r.x;
}

TEST(Examples, TimeBaselineFitsTheMeanReturnToGoPerStepAndRestores) {
  auto lib = example("time-baseline");
  Params p;
  p.set("decay", 0.5);
  p.set("max_steps", std::int64_t{3});
  auto v = make<pois::ValueFunction>(lib, "time-baseline", {}, p);
  Eigen::MatrixXd obs = Eigen::MatrixXd::Zero(1, 5);
  Eigen::VectorXd t(5), y(5), values(5);
  t << 0, 1, 0, 1, 7;  // step 7 shares the last entry (max_steps = 3)
  y << 4, 2, 6, 0, 1;
  v->predict(obs, t, values);
  EXPECT_EQ(values, Eigen::VectorXd::Zero(5));
  pois::Rng rng(1);
  pois::fit_in_one_block(*v, obs, t, y, rng);
  v->predict(obs, t, values);
  Eigen::VectorXd expected(5);
  expected << 5, 1, 5, 1, 1;
  EXPECT_EQ(values, expected);
  pois::fit_in_one_block(*v, obs, t, Eigen::VectorXd::Zero(5), rng);  // smoothed: half way to 0
  v->predict(obs, t, values);
  EXPECT_EQ(values, expected / 2);
  auto fresh = make<pois::ValueFunction>(lib, "time-baseline", {}, p);
  fresh->restore(v->state());
  Eigen::VectorXd again(5);
  fresh->predict(obs, t, again);
  EXPECT_EQ(again, values);
  EXPECT_THROW(fresh->restore(Eigen::VectorXd::Zero(2)), pois::ComponentError);
}

}  // namespace
