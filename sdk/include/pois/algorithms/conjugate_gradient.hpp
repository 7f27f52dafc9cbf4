// Conjugate gradient on A x = b for a symmetric positive-definite A known only through
// products A v (Hestenes and Stiefel 1952; the form of rllab's cg()).
#pragma once

#include <Eigen/Core>
#include <functional>
#include "pois/component.hpp"  // POIS_API

namespace pois {

struct ConjugateGradientResult {
  int iterations = 0;
  double residual = 0.0;   // |b - A x|^2 at the end
  bool breakdown = false;  // p^T A p <= 0 or not finite: A is not positive definite along p
};

using MatrixProduct = std::function<void(const Eigen::VectorXd& v, Eigen::VectorXd& out)>;

// From x = 0, at most `iterations` steps; stops once |r|^2 < residual_tolerance.
POIS_API ConjugateGradientResult conjugate_gradient(const MatrixProduct& product, const Eigen::VectorXd& b,
                                                    int iterations, double residual_tolerance,
                                                    Eigen::VectorXd& x);

}  // namespace pois
