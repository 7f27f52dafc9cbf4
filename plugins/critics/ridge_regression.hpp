// Ridge regression with rllab's regularisation escalation (LinearFeatureBaseline.fit).
#pragma once

#include <Eigen/Core>

namespace pois::critics_plugin {

struct RidgeSolution {
  Eigen::VectorXd coefficients;  // empty when no attempt gave a finite solution
  double regularisation = 0.0;   // the coefficient of the accepted (or last) attempt
  int attempts = 0;
};

// Solves (A + r I) x = b for r = r0, 10 r0, 100 r0, ... (`attempts` tries), taking the
// first r whose Cholesky factorisation succeeds and whose solution is finite. A is the
// normal matrix F F^T of the features, b = F y. rllab solves each attempt with lstsq and
// escalates on NaN; a Cholesky factor that does not exist (A + r I not positive definite
// in floating point, e.g. r lost against large entries of a singular design) is the
// failure this detects before it becomes NaN.
RidgeSolution solve_ridge(const Eigen::MatrixXd& normal_matrix, const Eigen::VectorXd& rhs,
                          double initial_regularisation, int attempts);

}  // namespace pois::critics_plugin
