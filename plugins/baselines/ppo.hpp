// PPO with the clipped surrogate (Schulman et al. 2017; thesis 3.6.1) on a
// diagonal-gaussian action policy. Per batch: A_t by GAE(gamma, gae_lambda) with the
// [value_function] critic (refitted each batch), standardised; then `epochs` passes over
// the batch in minibatches of `minibatch` steps (shuffled by Rng::derive(seed, iteration,
// epoch, minibatch_stream), the last one possibly smaller), each one Adam ascent step on
//   L(theta') = 1/m sum_t min(r_t A_t, clip(r_t, 1 - clip, 1 + clip) A_t),
//   r_t = pi_theta'(a_t|s_t) / pi_theta(a_t|s_t),
// whose gradient is 1/m sum_t [unclipped branch active] A_t r_t grad log pi_theta'(a_t|s_t).
// Adam's moments live across batches, as in OpenAI baselines.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pois/algorithm.hpp"
#include "pois/algorithms/adam.hpp"
#include "pois/algorithms/advantages.hpp"
#include "pois/algorithms/block_sums.hpp"
#include "pois/algorithms/parallel_policy.hpp"
#include "pois/settings.hpp"

namespace pois {

struct PpoSettings {
  double clip = 0.2;
  int epochs = 10;
  int minibatch = 64;
  double learning_rate = AdamSettings{}.learning_rate;
  double adam_beta1 = AdamSettings{}.beta1;
  double adam_beta2 = AdamSettings{}.beta2;
  double adam_epsilon = AdamSettings{}.epsilon;
  double gae_lambda = 0.95;
  bool normalize_advantages = true;

  AdamSettings adam() const { return {learning_rate, adam_beta1, adam_beta2, adam_epsilon}; }
};

// The sum over columns of min(r_t A_t, clip(r_t, 1 - clip, 1 + clip) A_t) with old
// log-densities `log_old` and advantages `advantages` at the distributions `dist`
// (2A x m); adds `weight` times its gradient with respect to `dist` to `upstream` (2A x m)
// when non-null.
double clipped_sum(const Eigen::Ref<const Eigen::MatrixXd>& dist,
                   const Eigen::Ref<const Eigen::MatrixXd>& actions,
                   const Eigen::Ref<const Eigen::VectorXd>& log_old,
                   const Eigen::Ref<const Eigen::VectorXd>& advantages, double clip, double weight,
                   Eigen::Ref<Eigen::MatrixXd>* upstream);
// Its mean over the m columns (the clipped objective), the gradient's weight 1/m. Public
// for the tests.
double clipped_objective(const Eigen::MatrixXd& dist, const Eigen::MatrixXd& actions,
                         const Eigen::VectorXd& log_old, const Eigen::VectorXd& advantages, double clip,
                         Eigen::MatrixXd* upstream);

class Ppo final : public Algorithm {
 public:
  static const SettingsSchema<PpoSettings>& settings_schema();
  // Its own columns (the common bound, bound_start and estimate stay empty: PPO has no
  // bound): clipped_objective and clipped_objective_start, the clipped surrogate at the
  // accepted and the behavioural policy; then, at the accepted policy over the whole batch,
  // clip_fraction (the share of steps whose probability ratio lies outside [1 - clip,
  // 1 + clip]) and approx_kl (the mean of log pi_old - log pi_new over the steps).
  static AlgorithmSpec spec();
  Ppo(const Params& settings, const AlgorithmComponents& components);
  Ppo(const PpoSettings& settings, const AlgorithmComponents& components);

  Behaviour behaviour() const override { return Behaviour::action_based; }
  const Eigen::VectorXd& parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& x) override;
  IterationReport update(const Batch& batch) override;
  // [updates; Adam state; value-function state].
  Eigen::VectorXd state() const override;
  void restore(const Eigen::VectorXd& state) override;
  // A distributed run: the batch's steps stay on their ranks; the advantages'
  // standardisation, the objective and each minibatch's gradient are block sums (a
  // minibatch's members gathered block by block), the critic's fit summed rounds, so every
  // rank takes the same Adam steps.
  bool distribute(Communicator* communicator) override {
    communicator_ = communicator;
    return true;
  }

 private:
  PpoSettings settings_;
  AlgorithmComponents components_;
  ParallelPolicy policy_;
  Adam adam_;
  Eigen::VectorXd theta_;
  std::uint64_t updates_ = 0;

  // The clipped objective over the whole batch at dist_, by block sums.
  double objective(const Batch& batch);
  // The spec's columns [clip_fraction, approx_kl] at dist_, by block sums.
  std::vector<double> accepted_diagnostics(const Batch& batch);

  Communicator* communicator_ = nullptr;
  BlockSums sums_;
  CriticBuffers critic_;
  Eigen::MatrixXd dist_;  // 2A x T at the behavioural theta (this rank's columns)
  Eigen::VectorXd log_old_, gradient_;
  std::vector<Eigen::Index> order_;
  // A minibatch's members in one block, gathered (capacity: the minibatch's size).
  Eigen::MatrixXd mb_obs_, mb_actions_, mb_dist_, mb_upstream_;
  Eigen::VectorXd mb_log_old_, mb_adv_;
};

}  // namespace pois
