// Hyperpolicy nu_rho(theta) = N(mu, diag(sigma^2)) with rho = [mu (d); log sigma (d)].
#pragma once

#include <pois/distribution.hpp>
#include <pois/params.hpp>

namespace pois::gaussian_plugin {

// rho is already in the family layout, so distribution() is the identity. With
// learn_std = false every gradient this class produces (log-density, divergence
// back-propagation, natural direction) has its log-sigma half zeroed.
class DiagonalGaussian final : public ParameterDistribution {
 public:
  DiagonalGaussian(const Params& params, const Context& context);
  static ParamSchema schema();

  std::string_view family() const override;
  std::size_t dimension() const override;
  std::size_t parameter_count() const override;
  Eigen::VectorXd initial_parameters(const Eigen::Ref<const Eigen::VectorXd>& theta0) const override;
  void sample(const Eigen::Ref<const Eigen::VectorXd>& rho, Rng& rng,
              Eigen::Ref<Eigen::VectorXd> theta) const override;
  void log_density(const Eigen::Ref<const Eigen::VectorXd>& rho,
                   const Eigen::Ref<const Eigen::MatrixXd>& thetas,
                   Eigen::Ref<Eigen::VectorXd> out) const override;
  void log_density_gradient(const Eigen::Ref<const Eigen::VectorXd>& rho,
                            const Eigen::Ref<const Eigen::MatrixXd>& thetas,
                            const Eigen::Ref<const Eigen::VectorXd>& coefficients,
                            Eigen::Ref<Eigen::VectorXd> gradient) const override;
  // Exact Fisher in (mu, log sigma): diag(1/sigma^2, 2).
  bool natural_direction(const Eigen::Ref<const Eigen::VectorXd>& rho,
                         const Eigen::Ref<const Eigen::VectorXd>& g,
                         Eigen::Ref<Eigen::VectorXd> out) const override;
  void mean(const Eigen::Ref<const Eigen::VectorXd>& rho, Eigen::Ref<Eigen::VectorXd> theta) const override;
  std::size_t distribution_size() const override;
  void distribution(const Eigen::Ref<const Eigen::VectorXd>& rho,
                    Eigen::Ref<Eigen::VectorXd> out) const override;
  // Adds the vector-Jacobian product (identity map) to `gradient`.
  void distribution_backward(const Eigen::Ref<const Eigen::VectorXd>& rho,
                             const Eigen::Ref<const Eigen::VectorXd>& upstream,
                             Eigen::Ref<Eigen::VectorXd> gradient) const override;
  // The marginal over a block is the diagonal Gaussian of the block's means and log stds:
  // [block; dim + block].
  std::vector<std::size_t> marginal_parameters(const std::vector<std::size_t>& block) const override;

 private:
  Eigen::Index dim_;
  double initial_std_;
  bool learn_std_;
};

}  // namespace pois::gaussian_plugin
