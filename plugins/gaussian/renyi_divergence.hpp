// Exact Renyi divergence D_alpha(P||Q) between diagonal Gaussians (spec section 3).
#pragma once

#include <pois/divergence.hpp>
#include <pois/params.hpp>

namespace pois::gaussian_plugin {

// Per coordinate, with z = (mu_P - mu_Q)/sigma_Q, r = sigma_P^2/sigma_Q^2 and
// u = alpha + (1 - alpha) r (the mixed variance over sigma_Q^2):
//   D_j = alpha/2 z^2/u - 1/(2(alpha-1)) [log u - (1 - alpha) log r]
// which is the closed form with the log-determinants written as sums of logs. Where
// u <= 0 the integral diverges and D = +inf.
class RenyiDivergence final : public Divergence {
 public:
  RenyiDivergence(const Params& params, const Context& context);
  explicit RenyiDivergence(double alpha);
  static ParamSchema schema();

  std::string_view family() const override;
  double order() const override;
  void evaluate(const Eigen::Ref<const Eigen::MatrixXd>& p, const Eigen::Ref<const Eigen::MatrixXd>& q,
                Eigen::Ref<Eigen::VectorXd> values) const override;
  void evaluate_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& p,
                              const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Eigen::VectorXd> values,
                              Eigen::Ref<Eigen::MatrixXd> grad_p) const override;

 private:
  double alpha_;
};

}  // namespace pois::gaussian_plugin
