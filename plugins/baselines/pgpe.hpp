// PGPE (Sehnke et al. 2010; thesis 3.4): the likelihood-ratio gradient of J(rho) =
// E_{theta ~ nu_rho}[R(theta)] over the [hyperpolicy], one step per batch through [step]:
//   g = 1/N sum_i grad_rho log nu_rho(theta_i) (R_i - b),
// with b the per-component variance-minimising baseline b_j = E[s_j^2 R] / E[s_j^2]
// (s = grad_rho log nu_rho(theta)), the batch mean, or none, each estimated without the
// episode (its antithetic pair) it is subtracted from, which keeps g unbiased. `symmetric`: the sampler draws
// antithetic pairs theta = mu +- eps (Sehnke's symmetric sampling); the same estimator on
// the pairs then has mu-components eps/sigma^2 (R+ - R-) with no baseline at all and
// log-sigma components weighted by (R+ + R-) / 2 - b, Sehnke's symmetric update in the
// log-sigma parametrisation.
#pragma once

#include <Eigen/Core>

#include "pois/algorithm.hpp"
#include "reinforce.hpp"

namespace pois {

struct PgpeSettings {
  BaselineKind baseline = BaselineKind::optimal;  // optimal | mean | none
  bool symmetric = false;
};

// out.col(i) = the baseline (`optimal` or `mean`; zero for the others) for episode i's
// scores.col(i) and values(i), estimated on the episodes outside i's group of `group`
// consecutive episodes (1: itself; 2: its antithetic pair). Each leave-out sum is the sum
// of the groups before plus the sum of the groups after, never a total minus the group:
// with one dominating episode, the subtraction would leave only rounding of that episode
// for the others' sum.
void leave_out_baselines(BaselineKind kind, const Eigen::MatrixXd& scores, const Eigen::VectorXd& values,
                         Eigen::Index group, Eigen::MatrixXd& out);

// g at rho for the batch's (theta_i, R_i).
void pgpe_gradient(const ParameterDistribution& hyperpolicy, const PgpeSettings& settings,
                   const Eigen::VectorXd& rho, const Eigen::MatrixXd& thetas, const Eigen::VectorXd& returns,
                   Eigen::VectorXd& gradient);

class Pgpe final : public Algorithm {
 public:
  static const SettingsSchema<PgpeSettings>& settings_schema();
  static AlgorithmSpec spec();
  Pgpe(const Params& settings, const AlgorithmComponents& components);
  Pgpe(const PgpeSettings& settings, const AlgorithmComponents& components);

  Behaviour behaviour() const override { return Behaviour::parameter_based; }
  const Eigen::VectorXd& parameters() const override { return rho_; }
  void set_parameters(const Eigen::VectorXd& x) override;
  IterationReport update(const Batch& batch) override;
  bool antithetic_sampling() const override { return settings_.symmetric; }
  // [step-rule state size; step-rule state].
  Eigen::VectorXd state() const override;
  void restore(const Eigen::VectorXd& state) override;

 private:
  PgpeSettings settings_;
  AlgorithmComponents components_;
  Eigen::VectorXd rho_, gradient_;
};

}  // namespace pois
