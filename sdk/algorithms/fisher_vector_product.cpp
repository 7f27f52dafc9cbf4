#include "pois/algorithms/fisher_vector_product.hpp"

#include <cmath>

namespace pois {

void GaussianFisherProduct::prepare(const Eigen::VectorXd& theta, const Eigen::MatrixXd& observations,
                                    const Eigen::MatrixXd& distribution, Eigen::Index first_column,
                                    Eigen::Index end_column) {
  theta_ = theta;
  first_ = first_column;
  end_ = end_column < 0 ? distribution.cols() : end_column;
  observations_ = &observations;
  distribution_ = &distribution;
  plus_.resize(distribution.rows(), distribution.cols());
  minus_.resize(distribution.rows(), distribution.cols());
}

void GaussianFisherProduct::product(const Eigen::VectorXd& v, double damping, Eigen::VectorXd& out) {
  out.setZero(v.size());
  const double norm = v.norm();
  const Eigen::Index t = distribution_->cols();
  if (!(norm > 0.0) || t == 0) {
    out = damping * v;
    return;
  }
  // h |v| is a small relative change of theta: central differences are then accurate to
  // about 1e-8 relative for smooth maps, exact up to rounding for linear ones.
  const double h = 1e-5 * (1.0 + theta_.norm()) / norm;
  shifted_ = theta_ + h * v;
  policy_.forward(shifted_, *observations_, plus_);
  shifted_ = theta_ - h * v;
  policy_.forward(shifted_, *observations_, minus_);
  // plus_ := M_t (J_t v) / T.
  const Eigen::Index a = distribution_->rows() / 2;
  const double scale = 1.0 / (2.0 * h * static_cast<double>(t));
  for (Eigen::Index c = first_; c < end_; ++c)
    for (Eigen::Index j = 0; j < a; ++j) {
      const double inv_var = std::exp(-2.0 * (*distribution_)(a + j, c));
      plus_(j, c) = (plus_(j, c) - minus_(j, c)) * scale * inv_var;
      plus_(a + j, c) = (plus_(a + j, c) - minus_(a + j, c)) * scale * 2.0;
    }
  policy_.backward(theta_, *observations_, plus_, out);
  out += damping * v;
}

}  // namespace pois
