#include <gtest/gtest.h>

#include <cmath>
#include <pois/component.hpp>
#include <pois/gaussian.hpp>
#include <pois/rng.hpp>

#include "diagonal_gaussian.hpp"
#include "finite_difference.hpp"

namespace {

using pois::gaussian_plugin::DiagonalGaussian;

DiagonalGaussian make(std::size_t d, bool learn_std = true) {
  pois::Params p = pois::Params::defaults(DiagonalGaussian::schema());
  p.set("learn_std", learn_std);
  pois::Context c;
  c.parameter_dim = d;
  return DiagonalGaussian(p, c);
}

struct Sample {
  Eigen::VectorXd rho;
  Eigen::MatrixXd thetas;
  Eigen::VectorXd coefficients;
};

Sample sample(pois::Rng& rng, const DiagonalGaussian& nu, Eigen::Index n) {
  const Eigen::Index d = static_cast<Eigen::Index>(nu.dimension());
  Sample s;
  s.rho.resize(2 * d);
  for (Eigen::Index j = 0; j < 2 * d; ++j) s.rho(j) = j < d ? rng.normal() : 0.3 * rng.normal();
  s.thetas.resize(d, n);
  for (Eigen::Index i = 0; i < n; ++i) nu.sample(s.rho, rng, s.thetas.col(i));
  s.coefficients.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) s.coefficients(i) = rng.normal();
  return s;
}

TEST(DiagonalGaussian, LogDensityMatchesSdkFormula) {
  pois::Rng rng(8);
  const DiagonalGaussian nu = make(3);
  const Sample s = sample(rng, nu, 6);
  Eigen::VectorXd out(6);
  nu.log_density(s.rho, s.thetas, out);
  for (Eigen::Index i = 0; i < 6; ++i)
    EXPECT_NEAR(out(i), pois::gaussian::log_density(s.rho.data(), s.thetas.col(i).data(), 3), 1e-12);
}

TEST(DiagonalGaussian, LogDensityGradientMatchesFiniteDifferences) {
  pois::Rng rng(9);
  const DiagonalGaussian nu = make(4);
  const Sample s = sample(rng, nu, 10);
  Eigen::VectorXd grad = Eigen::VectorXd::Ones(8);
  nu.log_density_gradient(s.rho, s.thetas, s.coefficients, grad);
  grad.array() -= 1.0;
  auto f = [&](const Eigen::VectorXd& rho) {
    Eigen::VectorXd l(10);
    nu.log_density(rho, s.thetas, l);
    return l.dot(s.coefficients);
  };
  const Eigen::VectorXd fd = pois::testing::central_difference(f, s.rho);
  EXPECT_LT(pois::testing::relative_error(grad, fd), 1e-5) << grad.transpose() << "\n" << fd.transpose();
}

TEST(DiagonalGaussian, NaturalDirectionIsInverseFisher) {
  const DiagonalGaussian nu = make(2);
  Eigen::VectorXd rho(4), g(4), out(4);
  rho << 0.1, -0.2, std::log(2.0), std::log(0.5);
  g << 1.0, 2.0, 3.0, 4.0;
  ASSERT_TRUE(nu.natural_direction(rho, g, out));
  EXPECT_NEAR(out(0), 4.0 * 1.0, 1e-12);
  EXPECT_NEAR(out(1), 0.25 * 2.0, 1e-12);
  EXPECT_NEAR(out(2), 1.5, 1e-12);
  EXPECT_NEAR(out(3), 2.0, 1e-12);
}

TEST(DiagonalGaussian, FixedStdZeroesLogSigmaGradients) {
  pois::Rng rng(10);
  const DiagonalGaussian nu = make(3, false);
  const Sample s = sample(rng, nu, 5);
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(6), out(6), up = Eigen::VectorXd::Ones(6);
  nu.log_density_gradient(s.rho, s.thetas, s.coefficients, grad);
  EXPECT_TRUE(grad.tail(3).isZero());
  EXPECT_FALSE(grad.head(3).isZero());
  nu.natural_direction(s.rho, up, out);
  EXPECT_TRUE(out.tail(3).isZero());
  grad.setZero();
  nu.distribution_backward(s.rho, up, grad);
  EXPECT_TRUE(grad.tail(3).isZero());
  EXPECT_TRUE(grad.head(3).isOnes());
}

TEST(DiagonalGaussian, SamplesHaveTheDistributionsMoments) {
  pois::Rng rng(2);
  const DiagonalGaussian nu = make(2);
  Eigen::VectorXd theta0(2);
  theta0 << 1.0, -3.0;
  Eigen::VectorXd rho = nu.initial_parameters(theta0);
  rho(3) = std::log(0.5);
  const int n = 20000;
  Eigen::MatrixXd t(2, n);
  for (int i = 0; i < n; ++i) nu.sample(rho, rng, t.col(i));
  const Eigen::VectorXd m = t.rowwise().mean();
  EXPECT_NEAR(m(0), 1.0, 0.03);
  EXPECT_NEAR(m(1), -3.0, 0.015);
  EXPECT_NEAR(std::sqrt((t.row(1).array() - m(1)).square().mean()), 0.5, 0.015);
  Eigen::VectorXd mean(2);
  nu.mean(rho, mean);
  EXPECT_EQ(mean, theta0);
}

}  // namespace
