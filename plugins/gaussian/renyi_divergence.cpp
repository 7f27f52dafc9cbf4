#include "renyi_divergence.hpp"

#include <cmath>
#include <limits>
#include <pois/component.hpp>
#include <stdexcept>
#include <string>

namespace pois::gaussian_plugin {

namespace {
void check_shapes(const Eigen::Ref<const Eigen::MatrixXd>& p, const Eigen::Ref<const Eigen::MatrixXd>& q,
                  const char* who) {
  if (p.rows() != q.rows() || p.cols() != q.cols() || p.rows() % 2 != 0)
    throw std::invalid_argument(std::string(who) +
                                ": p and q must have the same shape, 2d rows [mean; log std]");
}
}  // namespace

ParamSchema RenyiDivergence::schema() {
  return ParamSchema().real("alpha", 2.0, "order alpha (> 0, != 1; POIS bounds need 2)").greater_than(0.0);
}

RenyiDivergence::RenyiDivergence(const Params& params, const Context& /*context*/)
    : RenyiDivergence(params.real("alpha")) {}

RenyiDivergence::RenyiDivergence(double alpha) : alpha_(alpha) {
  if (!(alpha > 0.0) || !std::isfinite(alpha)) throw ParamError("alpha", "must be finite and > 0");
  if (alpha == 1.0)
    throw ParamError("alpha", "must not be 1: that is the KL divergence; use the 'kl' divergence");
}

std::string_view RenyiDivergence::family() const {
  return diagonal_gaussian;
}
double RenyiDivergence::order() const {
  return alpha_;
}

void RenyiDivergence::evaluate(const Eigen::Ref<const Eigen::MatrixXd>& p,
                               const Eigen::Ref<const Eigen::MatrixXd>& q,
                               Eigen::Ref<Eigen::VectorXd> values) const {
  check_shapes(p, q, "renyi");
  const Eigen::Index d = p.rows() / 2;
  const double a = alpha_, c = 1.0 / (2.0 * (a - 1.0));
  for (Eigen::Index t = 0; t < p.cols(); ++t) {
    double sum = 0.0;
    for (Eigen::Index j = 0; j < d; ++j) {
      const double log_r = 2.0 * (p(d + j, t) - q(d + j, t));
      const double u = a + (1.0 - a) * std::exp(log_r);
      if (!(u > 0.0)) {
        sum = std::numeric_limits<double>::infinity();
        break;
      }
      const double z = (p(j, t) - q(j, t)) * std::exp(-q(d + j, t));
      sum += 0.5 * a * z * z / u - c * (std::log(u) - (1.0 - a) * log_r);
    }
    values(t) = sum;
  }
}

void RenyiDivergence::evaluate_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& p,
                                             const Eigen::Ref<const Eigen::MatrixXd>& q,
                                             Eigen::Ref<Eigen::VectorXd> values,
                                             Eigen::Ref<Eigen::MatrixXd> grad_p) const {
  check_shapes(p, q, "renyi");
  const Eigen::Index d = p.rows() / 2;
  const double a = alpha_, c = 1.0 / (2.0 * (a - 1.0));
  for (Eigen::Index t = 0; t < p.cols(); ++t) {
    double sum = 0.0;
    for (Eigen::Index j = 0; j < d; ++j) {
      const double log_r = 2.0 * (p(d + j, t) - q(d + j, t));
      const double r = std::exp(log_r);
      const double u = a + (1.0 - a) * r;
      if (!(u > 0.0)) {
        sum = std::numeric_limits<double>::infinity();
        grad_p(j, t) = grad_p(d + j, t) = 0.0;
        continue;
      }
      const double inv_std_q = std::exp(-q(d + j, t));
      const double z = (p(j, t) - q(j, t)) * inv_std_q;
      sum += 0.5 * a * z * z / u - c * (std::log(u) - (1.0 - a) * log_r);
      // dD/dmu_P = alpha z / (sigma_Q u); dD/dlog sigma_P = alpha(alpha-1) z^2 r/u^2 + alpha (r-1)/u.
      grad_p(j, t) = a * z * inv_std_q / u;
      grad_p(d + j, t) = a * (a - 1.0) * z * z * r / (u * u) + a * (r - 1.0) / u;
    }
    values(t) = sum;
  }
}

}  // namespace pois::gaussian_plugin
