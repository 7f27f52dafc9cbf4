// The checker's own instruments: the finite-difference comparison and the test surrogate.
#include <gtest/gtest.h>

#include <cmath>

#include "conformance/finite_difference.hpp"
#include "conformance/quadratic_surrogate.hpp"

namespace pois::conformance {
namespace {

double wavy(const Eigen::VectorXd& x) {
  return (x.array().sin() * x.array().square()).sum();
}
Eigen::VectorXd wavy_gradient(const Eigen::VectorXd& x) {
  return (x.array().cos() * x.array().square() + 2.0 * x.array() * x.array().sin()).matrix();
}

TEST(GradientMismatch, AcceptsTheTrueGradientAndNamesAWrongCoordinate) {
  Eigen::VectorXd x(5);
  x << 0.3, -1.2, 2.5, 0.0, 7.0;
  EXPECT_FALSE(gradient_mismatch(wavy, x, wavy_gradient(x), "parameter"));
  Eigen::VectorXd wrong = wavy_gradient(x);
  wrong(2) *= 1.01;
  const auto message = gradient_mismatch(wavy, x, wrong, "parameter");
  ASSERT_TRUE(message);
  EXPECT_NE(message->find("parameter 2"), std::string::npos) << *message;
  EXPECT_TRUE(gradient_mismatch(wavy, x, Eigen::VectorXd::Constant(5, NAN), "parameter"));
  EXPECT_TRUE(gradient_mismatch(wavy, x, Eigen::VectorXd::Zero(4), "parameter"));  // wrong size
}

TEST(ColumnsDiffer, ToleratesRoundOffNotMore) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(3, 4), b = a;
  b(1, 2) += 1e-15;
  EXPECT_FALSE(columns_differ(a, b));
  b(1, 2) += 1e-9;
  const auto message = columns_differ(a, b, 10);
  ASSERT_TRUE(message);
  EXPECT_NE(message->find("column 12, row 1"), std::string::npos) << *message;
}

TEST(QuadraticSurrogate, IsConcaveWithItsDerivativesRightAndItsMaximiserKnown) {
  Eigen::VectorXd curvatures(4);
  curvatures << 1e3, 1e2, 10.0, 1.0;
  Rng rng(7);
  QuadraticSurrogate f(curvatures, rng);
  Eigen::VectorXd x0 = f.maximiser();
  x0(0) += 0.3;
  f.set_behavioural(x0);
  Eigen::VectorXd x = x0;
  x(1) -= 0.2;
  SurrogatePoint p;
  ASSERT_TRUE(f.evaluate(x, p, Derivatives::value_gradient_and_parts));
  EXPECT_DOUBLE_EQ(p.value, f.value(x));
  EXPECT_LT(p.value, 0.0);
  auto component = [&](auto pick) {
    return [&f, pick](const Eigen::VectorXd& y) {
      SurrogatePoint q;
      f.evaluate(y, q, Derivatives::value_only);
      return pick(q);
    };
  };
  EXPECT_FALSE(
      gradient_mismatch(component([](const SurrogatePoint& q) { return q.value; }), x, p.gradient, "x"));
  EXPECT_FALSE(gradient_mismatch(component([](const SurrogatePoint& q) { return q.estimate; }), x,
                                 p.estimate_gradient, "x"));
  EXPECT_FALSE(gradient_mismatch(component([](const SurrogatePoint& q) { return q.divergence; }), x,
                                 p.divergence_gradient, "x"));
  EXPECT_EQ(f.value(f.maximiser()), 0.0);
  EXPECT_DOUBLE_EQ(p.value, p.estimate - 0.25 * (p.divergence - 1.0));
  const long before = f.evaluations();
  f.evaluate(x, p, Derivatives::value_only);
  EXPECT_EQ(f.evaluations(), before + 1);  // value() does not count, evaluate() does
}

}  // namespace
}  // namespace pois::conformance
