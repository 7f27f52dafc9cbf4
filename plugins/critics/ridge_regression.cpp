#include "ridge_regression.hpp"

#include <Eigen/Cholesky>

namespace pois::critics_plugin {

RidgeSolution solve_ridge(const Eigen::MatrixXd& normal_matrix, const Eigen::VectorXd& rhs,
                          double initial_regularisation, int attempts) {
  RidgeSolution out;
  double r = initial_regularisation;
  const Eigen::Index d = normal_matrix.rows();
  for (int k = 0; k < attempts; ++k, r *= 10.0) {
    out.attempts = k + 1;
    out.regularisation = r;
    Eigen::MatrixXd a = normal_matrix;
    a.diagonal().array() += r;
    const Eigen::LLT<Eigen::MatrixXd> llt(a);
    if (llt.info() != Eigen::Success) continue;
    Eigen::VectorXd x = llt.solve(rhs);
    if (x.size() == d && x.allFinite()) {
      out.coefficients = std::move(x);
      return out;
    }
  }
  return out;
}

}  // namespace pois::critics_plugin
