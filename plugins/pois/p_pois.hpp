// P-POIS (spec section 6): parameter-based POIS over a hyperpolicy nu_rho.
#pragma once

#include <Eigen/Core>

#include "pois/algorithm.hpp"
#include "pois/algorithms/bound.hpp"
#include "pois/algorithms/bound_surrogate.hpp"
#include "pois/algorithms/offline_phase.hpp"
#include "pois/algorithms/pois_settings.hpp"

namespace pois {

// L(rho') = J(rho') - lambda sqrt(d2(nu_rho' || nu_rho) / N) (or an ESS/plain variant) on a
// batch of (theta_i, R_i) drawn from nu_rho. Log-weights l_i = log nu_rho'(theta_i) -
// log nu_rho(theta_i); d2 = exp(D_2) exact. SurrogatePoint::divergence is exp(D) of the
// divergence component (d2 for order 2; the d2 bounds refuse other orders). All buffers
// live across evaluations.
class PPoisSurrogate final : public BoundSurrogate {
 public:
  PPoisSurrogate(ParameterDistribution& hyperpolicy, Divergence& divergence, const PoisSettings& settings);

  // Sets the batch (the matrix must outlive the phase) and the behavioural rho; fixes lambda.
  void prepare(const Eigen::VectorXd& rho, const Eigen::MatrixXd& thetas, const Eigen::VectorXd& returns);
  const Bound& bound() const { return bound_; }
  // True when natural_gradient is on but the hyperpolicy has no closed-form Fisher.
  bool natural_fallback() const { return natural_fallback_; }

  std::size_t dimension() const override;
  void direction(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& out) override;
  const Eigen::VectorXd& last_log_weights() const override { return log_weights_; }

 protected:
  bool compute(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) override;

 private:
  ParameterDistribution& hyperpolicy_;
  Divergence& divergence_;
  PoisSettings settings_;
  Bound bound_;
  bool natural_fallback_ = false;

  const Eigen::MatrixXd* thetas_ = nullptr;
  Eigen::VectorXd values_;            // f_i: returns, centred when asked
  Eigen::VectorXd log_behavioural_;   // log nu_rho(theta_i)
  Eigen::MatrixXd behavioural_dist_;  // family parameters of nu_rho (one column)
  Eigen::VectorXd log_weights_, coefficients_, total_coefficients_;
  Eigen::MatrixXd target_dist_, divergence_gradient_;
  Eigen::VectorXd divergence_value_, upstream_;
};

// Spec section 6 on pois::Algorithm. Options: see pois_settings.hpp.
class PPois final : public Algorithm {
 public:
  static const SettingsSchema<PoisSettings>& settings_schema();
  static AlgorithmSpec spec();
  PPois(const Params& settings, const AlgorithmComponents& components);
  PPois(const PoisSettings& settings, const AlgorithmComponents& components);

  Behaviour behaviour() const override { return Behaviour::parameter_based; }
  const Eigen::VectorXd& parameters() const override { return rho_; }
  void set_parameters(const Eigen::VectorXd& x) override;
  IterationReport update(const Batch& batch) override;

 private:
  PoisSettings settings_;
  AlgorithmComponents components_;
  PPoisSurrogate surrogate_;
  Eigen::VectorXd rho_;
};

}  // namespace pois
