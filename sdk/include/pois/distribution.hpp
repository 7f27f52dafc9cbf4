// Parameter distributions (hyperpolicies) nu_rho(theta) for parameter-based methods.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string_view>
#include <vector>

#include "pois/component.hpp"
#include "pois/rng.hpp"

namespace pois {

class POIS_INTERFACE ParameterDistribution : public Component {
 public:
  virtual std::string_view family() const = 0;
  // Dimension of the sampled theta (Context::parameter_dim).
  virtual std::size_t dimension() const = 0;
  // Dimension of rho.
  virtual std::size_t parameter_count() const = 0;
  // rho of the first behavioural distribution, centred on the controller's initial theta.
  virtual Eigen::VectorXd initial_parameters(const Eigen::Ref<const Eigen::VectorXd>& theta0) const = 0;
  virtual void sample(const Eigen::Ref<const Eigen::VectorXd>& rho, Rng& rng,
                      Eigen::Ref<Eigen::VectorXd> theta) const = 0;
  // out(i) = log nu_rho(thetas.col(i)).
  virtual void log_density(const Eigen::Ref<const Eigen::VectorXd>& rho,
                           const Eigen::Ref<const Eigen::MatrixXd>& thetas,
                           Eigen::Ref<Eigen::VectorXd> out) const = 0;
  // Adds sum_i coefficients(i) * grad_rho log nu_rho(thetas.col(i)) to `gradient`.
  virtual void log_density_gradient(const Eigen::Ref<const Eigen::VectorXd>& rho,
                                    const Eigen::Ref<const Eigen::MatrixXd>& thetas,
                                    const Eigen::Ref<const Eigen::VectorXd>& coefficients,
                                    Eigen::Ref<Eigen::VectorXd> gradient) const = 0;
  // Writes F(rho)^{-1} g and returns true when the Fisher information has a closed form.
  virtual bool natural_direction(const Eigen::Ref<const Eigen::VectorXd>& /*rho*/,
                                 const Eigen::Ref<const Eigen::VectorXd>& /*g*/,
                                 Eigen::Ref<Eigen::VectorXd> /*out*/) const {
    return false;
  }
  // The deterministic parameters a learned hyperpolicy stands for (evaluation).
  virtual void mean(const Eigen::Ref<const Eigen::VectorXd>& rho,
                    Eigen::Ref<Eigen::VectorXd> theta) const = 0;
  // Family distribution parameters of nu_rho, and the vector-Jacobian product back to rho.
  virtual std::size_t distribution_size() const = 0;
  virtual void distribution(const Eigen::Ref<const Eigen::VectorXd>& rho,
                            Eigen::Ref<Eigen::VectorXd> out) const = 0;
  virtual void distribution_backward(const Eigen::Ref<const Eigen::VectorXd>& rho,
                                     const Eigen::Ref<const Eigen::VectorXd>& upstream,
                                     Eigen::Ref<Eigen::VectorXd> gradient) const = 0;

  // Grouped methods (N-POIS). When nu_rho factorises into independent marginals over
  // blocks of theta: the indices into rho of the marginal over the theta coordinates
  // `block` (increasing, distinct), in the rho layout of the same distribution created
  // with parameter_dim = block.size() (same parameters). Empty: no such factorisation.
  virtual std::vector<std::size_t> marginal_parameters(const std::vector<std::size_t>& /*block*/) const {
    return {};
  }
};

}  // namespace pois
