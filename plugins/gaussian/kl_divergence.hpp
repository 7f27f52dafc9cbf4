// Exact KL(P||Q) between diagonal Gaussians (Renyi order 1).
#pragma once

#include <pois/divergence.hpp>
#include <pois/params.hpp>

namespace pois::gaussian_plugin {

// Per coordinate, with z = (mu_P - mu_Q)/sigma_Q and r = sigma_P^2/sigma_Q^2:
//   KL_j = (r + z^2 - 1 - log r) / 2.
class KlDivergence final : public Divergence {
 public:
  KlDivergence(const Params& params, const Context& context);
  KlDivergence() = default;
  static ParamSchema schema();

  std::string_view family() const override;
  double order() const override;
  void evaluate(const Eigen::Ref<const Eigen::MatrixXd>& p, const Eigen::Ref<const Eigen::MatrixXd>& q,
                Eigen::Ref<Eigen::VectorXd> values) const override;
  void evaluate_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& p,
                              const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Eigen::VectorXd> values,
                              Eigen::Ref<Eigen::MatrixXd> grad_p) const override;
};

}  // namespace pois::gaussian_plugin
