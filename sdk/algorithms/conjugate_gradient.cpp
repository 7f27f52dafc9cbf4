#include "pois/algorithms/conjugate_gradient.hpp"

#include <cmath>

namespace pois {

ConjugateGradientResult conjugate_gradient(const MatrixProduct& product, const Eigen::VectorXd& b,
                                           int iterations, double residual_tolerance, Eigen::VectorXd& x) {
  ConjugateGradientResult result;
  x.setZero(b.size());
  Eigen::VectorXd r = b, p = b, q(b.size());
  double rr = r.squaredNorm();
  for (int k = 0; k < iterations && rr >= residual_tolerance; ++k) {
    product(p, q);
    const double pq = p.dot(q);
    if (!(pq > 0.0) || !std::isfinite(pq)) {
      result.breakdown = true;
      break;
    }
    const double alpha = rr / pq;
    x += alpha * p;
    r -= alpha * q;
    const double rr_new = r.squaredNorm();
    p = r + (rr_new / rr) * p;
    rr = rr_new;
    result.iterations = k + 1;
  }
  result.residual = rr;
  return result;
}

}  // namespace pois
