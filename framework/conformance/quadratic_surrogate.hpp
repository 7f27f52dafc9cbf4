// The smooth test surrogate step rules and optimizers are checked on: a concave quadratic
// L(x) = -1/2 (x - x*)^T A (x - x*) with its maximiser x* known, offered through the SDK's
// Surrogate interface with a divergence d2 = 1 + 1/2 |x - x_b|^2 from a behavioural point
// x_b and the estimate J = L + lambda (d2 - 1), so every part a rule may ask for exists.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>

#include "pois/optimization.hpp"
#include "pois/rng.hpp"

namespace pois::conformance {

class QuadraticSurrogate final : public Surrogate {
 public:
  // A with eigenvalues `curvatures` in a random rotation, x* random; x_b = x0.
  QuadraticSurrogate(const Eigen::VectorXd& curvatures, Rng& rng);

  std::size_t dimension() const override { return static_cast<std::size_t>(x_star_.size()); }
  bool evaluate(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) override;
  void direction(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& out) override;

  // L(x), computed without counting an evaluation.
  double value(const Eigen::VectorXd& x) const;
  const Eigen::VectorXd& maximiser() const { return x_star_; }
  void set_behavioural(const Eigen::VectorXd& x) { x_b_ = x; }
  // Evaluations so far; evaluate() throws after `hard_limit` (a rule that never stops).
  long evaluations() const { return evaluations_; }
  static constexpr long hard_limit = 100000;

 private:
  Eigen::MatrixXd a_;
  Eigen::VectorXd x_star_, x_b_;
  double lambda_ = 0.25;
  long evaluations_ = 0;
};

}  // namespace pois::conformance
