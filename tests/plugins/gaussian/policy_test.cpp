#include <gtest/gtest.h>

#include <cmath>
#include <pois/component.hpp>
#include <pois/rng.hpp>

#include "finite_difference.hpp"
#include "linear_controller.hpp"
#include "linear_policy.hpp"
#include "spaces.hpp"

namespace {

using pois::gaussian_plugin::LinearController;
using pois::gaussian_plugin::LinearPolicy;

using pois::testing::spaces;

pois::Params policy_params(bool bias, double clip = 5.0) {
  pois::Params p = pois::Params::defaults(LinearPolicy::schema());
  p.set("bias", bias);
  p.set("clip", clip);
  return p;
}

Eigen::VectorXd random_vector(pois::Rng& rng, Eigen::Index n) {
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = rng.normal();
  return v;
}

TEST(LinearPolicy, BackwardMatchesFiniteDifferences) {
  pois::Rng rng(3);
  for (bool bias : {false, true}) {
    LinearPolicy policy(policy_params(bias, 2.0), spaces(3, 2));
    const Eigen::Index p = static_cast<Eigen::Index>(policy.parameter_count());
    EXPECT_EQ(p, 3 * 2 + (bias ? 2 : 0) + 2);
    const Eigen::VectorXd theta = random_vector(rng, p);
    Eigen::MatrixXd obs(3, 7), up(4, 7);
    for (Eigen::Index i = 0; i < obs.size(); ++i) obs.data()[i] = 1.5 * rng.normal();  // some beyond the clip
    for (Eigen::Index i = 0; i < up.size(); ++i) up.data()[i] = rng.normal();
    Eigen::VectorXd grad = Eigen::VectorXd::Constant(p, 0.25);  // backward adds
    policy.backward(theta, obs, up, grad);
    grad.array() -= 0.25;
    auto f = [&](const Eigen::VectorXd& x) {
      Eigen::MatrixXd dist(4, 7);
      policy.forward(x, obs, dist);
      return (dist.array() * up.array()).sum();
    };
    const Eigen::VectorXd fd = pois::testing::central_difference(f, theta);
    EXPECT_LT(pois::testing::relative_error(grad, fd), 1e-5) << grad.transpose() << "\n" << fd.transpose();
  }
}

TEST(LinearPolicy, ClipsObservationsAndLayout) {
  LinearPolicy policy(policy_params(true), spaces(2, 1));
  Eigen::VectorXd theta(4);
  theta << 2.0, -1.0, 0.5, std::log(0.3);  // W = [2, -1], b = 0.5, log std
  Eigen::MatrixXd obs(2, 2), dist(2, 2);
  obs << 1.0, 10.0, 2.0, -7.0;
  policy.forward(theta, obs, dist);
  EXPECT_DOUBLE_EQ(dist(0, 0), 2.0 * 1.0 - 1.0 * 2.0 + 0.5);
  EXPECT_DOUBLE_EQ(dist(0, 1), 2.0 * 5.0 - 1.0 * -5.0 + 0.5);  // clipped to [-5, 5]
  EXPECT_DOUBLE_EQ(dist(1, 0), std::log(0.3));
  EXPECT_DOUBLE_EQ(dist(1, 1), std::log(0.3));
}

TEST(LinearPolicy, InitialParameters) {
  pois::Params params = policy_params(false);
  params.set("initial_std", 0.5);
  LinearPolicy policy(params, spaces(3, 2));
  pois::Rng rng(1);
  const Eigen::VectorXd theta = policy.initial_parameters(rng);
  EXPECT_TRUE(theta.head(6).isZero());
  EXPECT_NEAR(theta(6), std::log(0.5), 1e-15);
  params.set("initial_weights_std", 0.1);
  LinearPolicy noisy(params, spaces(3, 2));
  EXPECT_FALSE(noisy.initial_parameters(rng).head(6).isZero());
}

TEST(LinearController, ActsWithOwnParametersPerLane) {
  pois::Params params = pois::Params::defaults(LinearController::schema());
  LinearController controller(params, spaces(3, 2));
  ASSERT_EQ(controller.parameter_count(), 8u);
  pois::Rng rng(4);
  Eigen::MatrixXd thetas(8, 5), obs(3, 5), actions(2, 5);
  for (Eigen::Index i = 0; i < thetas.size(); ++i) thetas.data()[i] = rng.normal();
  for (Eigen::Index i = 0; i < obs.size(); ++i) obs.data()[i] = 3.0 * rng.normal();
  controller.act(thetas, obs, actions);
  for (Eigen::Index k = 0; k < 5; ++k) {
    const Eigen::Map<const Eigen::MatrixXd> w(thetas.col(k).data(), 2, 3);
    const Eigen::VectorXd expected = w * obs.col(k) + thetas.col(k).tail(2);
    EXPECT_LT((actions.col(k) - expected).norm(), 1e-12);
  }
  params.set("bias", false);
  params.set("clip", 1.0);
  LinearController clipped(params, spaces(3, 2));
  ASSERT_EQ(clipped.parameter_count(), 6u);
  Eigen::MatrixXd a2(2, 5);
  clipped.act(thetas.topRows(6), obs, a2);
  for (Eigen::Index k = 0; k < 5; ++k) {
    const Eigen::Map<const Eigen::MatrixXd> w(thetas.col(k).data(), 2, 3);
    const Eigen::VectorXd expected = w * obs.col(k).cwiseMax(-1.0).cwiseMin(1.0);
    EXPECT_LT((a2.col(k) - expected).norm(), 1e-12);
  }
}

}  // namespace
