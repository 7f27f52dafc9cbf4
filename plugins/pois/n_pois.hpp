// N-POIS (spec section 6, thesis 5.3.4): P-POIS with the hyperpolicy split into groups.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "p_pois.hpp"
#include "pois/algorithm.hpp"
#include "pois/algorithms/offline_phase.hpp"
#include "pois/algorithms/pois_settings.hpp"

namespace pois {

// The controller's parameters are partitioned into groups (Controller::parameter_groups:
// "neuron" = each neuron's incoming weights and bias, "layer", or "all"). The hyperpolicy
// must factorise over them (ParameterDistribution::marginal_parameters); group m is
// learned with its own instance nu_m of the hyperpolicy over its block of theta:
//   w_{m,i} = nu_{rho_m'}(theta_{i,m}) / nu_{rho_m}(theta_{i,m}),  d2(nu_{rho_m'} || nu_{rho_m}),
// its own bound L_m (lambda from the same returns), natural gradient and line search, all
// on the same batch, each group starting from the behavioural rho. This is exactly one
// P-POIS offline phase per group (PPoisSurrogate on the group's block), so "all" is
// P-POIS itself.
//
// The iteration's report: bound, bound_start and estimate are means over groups;
// divergence the largest group d2; ess the smallest group ESS; gradient_norm the root of
// the sum of squared group norms; step_size the mean; offline_iterations the largest
// group count; evaluations and rollbacks sums; log_weights the joint weights (the sum of
// the groups' log-weights at their accepted targets).
class NPois final : public Algorithm {
 public:
  // P-POIS's settings with N-POIS's defaults, and `grouping`.
  static const SettingsSchema<PoisSettings>& settings_schema();
  static AlgorithmSpec spec();
  NPois(const Params& settings, const AlgorithmComponents& components);
  NPois(const PoisSettings& settings, const AlgorithmComponents& components);

  Behaviour behaviour() const override { return Behaviour::parameter_based; }
  const Eigen::VectorXd& parameters() const override { return rho_; }
  void set_parameters(const Eigen::VectorXd& x) override;
  IterationReport update(const Batch& batch) override;

  std::size_t groups() const { return groups_.size(); }
  // Theta coordinates and rho indices of group m.
  const std::vector<std::size_t>& block(std::size_t m) const { return groups_[m].block; }
  const std::vector<std::size_t>& rho_indices(std::size_t m) const { return groups_[m].rho_indices; }
  // Group m's surrogate (valid after update(); for tests).
  PPoisSurrogate& surrogate(std::size_t m) { return *groups_[m].surrogate; }

 private:
  struct Group {
    std::vector<std::size_t> block;                // theta coordinates
    std::vector<std::size_t> rho_indices;          // into rho
    std::shared_ptr<ParameterDistribution> owned;  // empty when the full hyperpolicy is used
    ParameterDistribution* hyperpolicy = nullptr;
    std::unique_ptr<PPoisSurrogate> surrogate;
    Eigen::MatrixXd thetas;  // |block| x N, this batch's theta_i restricted to the block
    Eigen::VectorXd rho;     // behavioural rho_m
  };

  PoisSettings settings_;
  AlgorithmComponents components_;
  std::vector<Group> groups_;
  Eigen::VectorXd rho_, next_;
};

// Reference defaults of N-POIS: P-POIS's (self-normalised, natural gradient, 100 offline
// iterations) with the ESS bound of the thesis's N-POIS surrogate (max-ess).
PoisSettings n_pois_defaults();

}  // namespace pois
