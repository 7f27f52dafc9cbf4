#include "conformance/quadratic_surrogate.hpp"

#include <Eigen/QR>
#include <cmath>
#include <stdexcept>

namespace pois::conformance {

QuadraticSurrogate::QuadraticSurrogate(const Eigen::VectorXd& curvatures, Rng& rng) {
  const Eigen::Index n = curvatures.size();
  Eigen::MatrixXd m(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) m(i, j) = rng.normal();
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(m).householderQ();
  a_ = q * curvatures.asDiagonal() * q.transpose();
  a_ = 0.5 * (a_ + a_.transpose());
  x_star_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) x_star_(i) = rng.normal();
  x_b_ = x_star_;
}

double QuadraticSurrogate::value(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd d = x - x_star_;
  return -0.5 * d.dot(a_ * d);
}

bool QuadraticSurrogate::evaluate(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) {
  if (++evaluations_ > hard_limit)
    throw std::runtime_error("test surrogate: more than " + std::to_string(hard_limit) + " evaluations");
  if (x.size() != x_star_.size())
    throw std::invalid_argument("test surrogate: a point of dimension " + std::to_string(x.size()) +
                                ", expected " + std::to_string(x_star_.size()));
  const Eigen::VectorXd d = x - x_star_, e = x - x_b_;
  out.value = -0.5 * d.dot(a_ * d);
  out.divergence = 1.0 + 0.5 * e.squaredNorm();
  out.estimate = out.value + lambda_ * (out.divergence - 1.0);
  if (what != Derivatives::value_only) out.gradient = -(a_ * d);
  if (what == Derivatives::value_gradient_and_parts) {
    out.divergence_gradient = e;
    out.estimate_gradient = out.gradient + lambda_ * e;
  }
  return std::isfinite(out.value) && std::isfinite(out.estimate);
}

void QuadraticSurrogate::direction(const Eigen::VectorXd& /*x*/, const Eigen::VectorXd& g,
                                   Eigen::VectorXd& out) {
  out = g;
}

}  // namespace pois::conformance
