// TRPO (Schulman et al. 2015; thesis 3.5.1) on a diagonal-gaussian action policy:
//   maximise L(theta') = 1/T sum_t pi_theta'(a_t|s_t) / pi_theta(a_t|s_t) A_t
//   subject to KL(theta') = 1/T sum_t KL(pi_theta(.|s_t) || pi_theta'(.|s_t)) <= max_kl.
// A_t by GAE(gamma, gae_lambda) with the [value_function] critic, standardised. The
// natural direction x ~ F^-1 g comes from cg_iterations of conjugate gradient on
// Fisher-vector products (F + cg_damping I) v, F never formed; the full step is
// sqrt(2 max_kl / x^T (F + cg_damping I) x) x, shrunk by backtrack_ratio up to
// max_backtracks times until L improves and the KL of the [divergence] component (the
// gaussian plugin's exact `kl`) is <= max_kl. When no candidate qualifies the policy
// stays where it was (rllab's "line search condition violated").
#pragma once

#include <Eigen/Core>

#include "pois/algorithm.hpp"
#include "pois/algorithms/advantages.hpp"
#include "pois/algorithms/block_sums.hpp"
#include "pois/algorithms/fisher_vector_product.hpp"
#include "pois/algorithms/parallel_policy.hpp"
#include "pois/settings.hpp"

namespace pois {

struct TrpoSettings {
  double max_kl = 0.01;
  int cg_iterations = 10;
  double cg_damping = 0.1;
  double backtrack_ratio = 0.8;
  int max_backtracks = 15;
  double gae_lambda = 0.98;
  bool normalize_advantages = true;
};

class Trpo final : public Algorithm {
 public:
  static const SettingsSchema<TrpoSettings>& settings_schema();
  // Its own columns (the common bound, bound_start, estimate and divergence stay empty:
  // TRPO's surrogate is no bound, its KL no Renyi d2): surrogate and surrogate_start at the
  // accepted and the behavioural theta, kl (mean KL of the accepted step), backtracks
  // (line-search candidates rejected before the accepted one, or all of them when none was
  // accepted), cg_residual (|F x - g|^2 where the conjugate gradient stopped).
  static AlgorithmSpec spec();
  Trpo(const Params& settings, const AlgorithmComponents& components);
  Trpo(const TrpoSettings& settings, const AlgorithmComponents& components);

  Behaviour behaviour() const override { return Behaviour::action_based; }
  const Eigen::VectorXd& parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& x) override;
  IterationReport update(const Batch& batch) override;
  // [updates; value-function state].
  Eigen::VectorXd state() const override;
  void restore(const Eigen::VectorXd& state) override;
  // A distributed run: every pass over the batch covers this rank's blocks of steps and
  // only sums cross the network (the surrogate and mean KL, the gradient, each
  // Fisher-vector product, the critic's fit), added in block order; every rank then runs
  // the same conjugate gradient and line search on the same numbers.
  bool distribute(Communicator* communicator) override {
    communicator_ = communicator;
    return true;
  }

  // The pieces of an update, public for the tests. After prepare(): the surrogate and
  // mean KL at a candidate, the gradient of L at theta, and Fisher-vector products.
  void prepare(const Batch& batch, const Eigen::VectorXd& advantages);
  double surrogate(const Eigen::VectorXd& candidate);  // also sets last_kl()
  double last_kl() const { return last_kl_; }
  const Eigen::VectorXd& gradient() const { return gradient_; }
  void fisher_product(const Eigen::VectorXd& v, Eigen::VectorXd& out);
  // Natural direction, full step and line search from theta; returns the accepted point
  // (theta when rejected).
  Eigen::VectorXd search(IterationReport& report);

 private:
  TrpoSettings settings_;
  AlgorithmComponents components_;
  ParallelPolicy policy_;
  GaussianFisherProduct fisher_;
  Eigen::VectorXd theta_;
  std::uint64_t updates_ = 0;

  Communicator* communicator_ = nullptr;
  BlockSums sums_;
  Eigen::Index first_ = 0, end_ = 0;  // this rank's columns of the batch
  const Batch* batch_ = nullptr;
  CriticBuffers critic_;
  Eigen::VectorXd advantages_, log_old_, gradient_, kl_;
  Eigen::MatrixXd old_dist_, new_dist_, upstream_;
  double last_kl_ = 0.0;
};

}  // namespace pois
