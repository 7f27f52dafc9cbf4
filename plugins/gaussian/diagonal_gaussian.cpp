#include "diagonal_gaussian.hpp"

#include <cmath>
#include <pois/component.hpp>
#include <pois/gaussian.hpp>
#include <stdexcept>

namespace pois::gaussian_plugin {

ParamSchema DiagonalGaussian::schema() {
  return ParamSchema()
      .real("initial_std", 1.0, "initial sigma of every parameter")
      .greater_than(0.0)
      .boolean("learn_std", true, "learn log sigma (false: only the mean moves)");
}

DiagonalGaussian::DiagonalGaussian(const Params& params, const Context& context)
    : dim_(static_cast<Eigen::Index>(context.parameter_dim)),
      initial_std_(params.real("initial_std")),
      learn_std_(params.boolean("learn_std")) {
  if (dim_ == 0) throw std::invalid_argument("diagonal-gaussian needs a parameter dimension > 0");
}

std::string_view DiagonalGaussian::family() const {
  return diagonal_gaussian;
}
std::size_t DiagonalGaussian::dimension() const {
  return static_cast<std::size_t>(dim_);
}
std::size_t DiagonalGaussian::parameter_count() const {
  return static_cast<std::size_t>(2 * dim_);
}
std::size_t DiagonalGaussian::distribution_size() const {
  return static_cast<std::size_t>(2 * dim_);
}

Eigen::VectorXd DiagonalGaussian::initial_parameters(const Eigen::Ref<const Eigen::VectorXd>& theta0) const {
  if (theta0.size() != dim_) throw std::invalid_argument("diagonal-gaussian: theta0 has the wrong size");
  Eigen::VectorXd rho(2 * dim_);
  rho.head(dim_) = theta0;
  rho.tail(dim_).setConstant(std::log(initial_std_));
  return rho;
}

void DiagonalGaussian::sample(const Eigen::Ref<const Eigen::VectorXd>& rho, Rng& rng,
                              Eigen::Ref<Eigen::VectorXd> theta) const {
  gaussian::sample(rho.data(), dim_, rng, theta.data());
}

void DiagonalGaussian::log_density(const Eigen::Ref<const Eigen::VectorXd>& rho,
                                   const Eigen::Ref<const Eigen::MatrixXd>& thetas,
                                   Eigen::Ref<Eigen::VectorXd> out) const {
  // Dimension-outer loops: 1/sigma_j is computed once per dimension, not once per sample.
  // This is the inner loop of every P-POIS surrogate evaluation.
  const Eigen::Index n = thetas.cols();
  double constant = 0.0;
  for (Eigen::Index j = 0; j < dim_; ++j) constant -= rho(dim_ + j) + gaussian::half_log_two_pi;
  out.setConstant(constant);
  for (Eigen::Index j = 0; j < dim_; ++j) {
    const double mu = rho(j), inv_std = std::exp(-rho(dim_ + j));
    for (Eigen::Index i = 0; i < n; ++i) {
      const double z = (thetas(j, i) - mu) * inv_std;
      out(i) -= 0.5 * z * z;
    }
  }
}

void DiagonalGaussian::log_density_gradient(const Eigen::Ref<const Eigen::VectorXd>& rho,
                                            const Eigen::Ref<const Eigen::MatrixXd>& thetas,
                                            const Eigen::Ref<const Eigen::VectorXd>& coefficients,
                                            Eigen::Ref<Eigen::VectorXd> gradient) const {
  // d/dmu_j = (t_j - mu_j) / sigma_j^2;  d/dlog sigma_j = (t_j - mu_j)^2 / sigma_j^2 - 1.
  const Eigen::Index n = thetas.cols();
  const double csum = coefficients.sum();
  for (Eigen::Index j = 0; j < dim_; ++j) {
    const double mu = rho(j), inv_var = std::exp(-2.0 * rho(dim_ + j));
    double s1 = 0.0, s2 = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double d = thetas(j, i) - mu, cd = coefficients(i) * d;
      s1 += cd;
      s2 += cd * d;
    }
    gradient(j) += s1 * inv_var;
    if (learn_std_) gradient(dim_ + j) += s2 * inv_var - csum;
  }
}

bool DiagonalGaussian::natural_direction(const Eigen::Ref<const Eigen::VectorXd>& rho,
                                         const Eigen::Ref<const Eigen::VectorXd>& g,
                                         Eigen::Ref<Eigen::VectorXd> out) const {
  for (Eigen::Index j = 0; j < dim_; ++j) {
    out(j) = std::exp(2.0 * rho(dim_ + j)) * g(j);
    out(dim_ + j) = learn_std_ ? 0.5 * g(dim_ + j) : 0.0;
  }
  return true;
}

void DiagonalGaussian::mean(const Eigen::Ref<const Eigen::VectorXd>& rho,
                            Eigen::Ref<Eigen::VectorXd> theta) const {
  theta = rho.head(dim_);
}

void DiagonalGaussian::distribution(const Eigen::Ref<const Eigen::VectorXd>& rho,
                                    Eigen::Ref<Eigen::VectorXd> out) const {
  out = rho;
}

void DiagonalGaussian::distribution_backward(const Eigen::Ref<const Eigen::VectorXd>& /*rho*/,
                                             const Eigen::Ref<const Eigen::VectorXd>& upstream,
                                             Eigen::Ref<Eigen::VectorXd> gradient) const {
  gradient.head(dim_) += upstream.head(dim_);
  if (learn_std_) gradient.tail(dim_) += upstream.tail(dim_);
}

}  // namespace pois::gaussian_plugin

namespace pois::gaussian_plugin {

std::vector<std::size_t> DiagonalGaussian::marginal_parameters(const std::vector<std::size_t>& block) const {
  std::vector<std::size_t> indices;
  indices.reserve(2 * block.size());
  for (std::size_t j : block) {
    if (j >= static_cast<std::size_t>(dim_))
      throw std::invalid_argument("diagonal-gaussian: marginal block index out of range");
    indices.push_back(j);
  }
  for (std::size_t j : block) indices.push_back(static_cast<std::size_t>(dim_) + j);
  return indices;
}

}  // namespace pois::gaussian_plugin
