#include "kl_divergence.hpp"

#include <cmath>
#include <pois/component.hpp>
#include <stdexcept>

namespace pois::gaussian_plugin {

ParamSchema KlDivergence::schema() {
  return ParamSchema();
}

KlDivergence::KlDivergence(const Params& /*params*/, const Context& /*context*/) {}

std::string_view KlDivergence::family() const {
  return diagonal_gaussian;
}
double KlDivergence::order() const {
  return 1.0;
}

void KlDivergence::evaluate(const Eigen::Ref<const Eigen::MatrixXd>& p,
                            const Eigen::Ref<const Eigen::MatrixXd>& q,
                            Eigen::Ref<Eigen::VectorXd> values) const {
  if (p.rows() != q.rows() || p.cols() != q.cols() || p.rows() % 2 != 0)
    throw std::invalid_argument("kl: p and q must have the same shape, 2d rows [mean; log std]");
  const Eigen::Index d = p.rows() / 2;
  for (Eigen::Index t = 0; t < p.cols(); ++t) {
    double sum = 0.0;
    for (Eigen::Index j = 0; j < d; ++j) {
      const double log_r = 2.0 * (p(d + j, t) - q(d + j, t));
      const double z = (p(j, t) - q(j, t)) * std::exp(-q(d + j, t));
      sum += 0.5 * (std::exp(log_r) + z * z - 1.0 - log_r);
    }
    values(t) = sum;
  }
}

void KlDivergence::evaluate_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& p,
                                          const Eigen::Ref<const Eigen::MatrixXd>& q,
                                          Eigen::Ref<Eigen::VectorXd> values,
                                          Eigen::Ref<Eigen::MatrixXd> grad_p) const {
  evaluate(p, q, values);
  const Eigen::Index d = p.rows() / 2;
  for (Eigen::Index t = 0; t < p.cols(); ++t)
    for (Eigen::Index j = 0; j < d; ++j) {
      const double inv_std_q = std::exp(-q(d + j, t));
      grad_p(j, t) = (p(j, t) - q(j, t)) * inv_std_q * inv_std_q;
      grad_p(d + j, t) = std::exp(2.0 * (p(d + j, t) - q(d + j, t))) - 1.0;
    }
}

}  // namespace pois::gaussian_plugin
