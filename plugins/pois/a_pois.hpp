// A-POIS (spec section 5): action-based POIS over a stochastic action policy.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pois/algorithm.hpp"
#include "pois/algorithms/bound.hpp"
#include "pois/algorithms/bound_surrogate.hpp"
#include "pois/algorithms/offline_phase.hpp"
#include "pois/algorithms/parallel_policy.hpp"
#include "pois/algorithms/pois_settings.hpp"

namespace pois {

// L(theta') = J(theta') - lambda sqrt(d2hat / N) (or an ESS/plain variant) on a batch of
// trajectories collected with pi_theta:
//   l_i = sum_t [log pi_theta'(a_t|s_t) - log pi_theta(a_t|s_t)]
//   d2hat = (1/N) sum_i exp(sum_t D_2(pi_theta'(.|s_t) || pi_theta(.|s_t))), in log space.
// (With a divergence of another order, used by the J and ESS bounds, the same product of
// exp(D) is reported as the divergence.) Every evaluation makes one forward() over all T
// states of the batch and, with gradients, one backward(), both split over the pool's
// workers (see ParallelPolicy); all buffers are sized in prepare() and reused.
class APoisSurrogate final : public BoundSurrogate {
 public:
  // `make_policy` makes further instances of `policy` for the chunks of a batch; without
  // it (or without a pool of several workers) evaluations run on the calling thread.
  APoisSurrogate(ActionPolicy& policy, Divergence& divergence, const PoisSettings& settings,
                 ParallelPolicy::Factory make_policy = {}, WorkerPool* pool = nullptr);

  // Sets the batch (must outlive the phase) and the behavioural theta; fixes lambda.
  void prepare(const Eigen::VectorXd& theta, const Batch& batch);
  // A distributed run: the surrogate reads only this rank's episodes' steps, gathers the
  // per-episode log-weights and divergences (N numbers each) and sums the gradient's
  // block partials over the ranks in block order (ParallelPolicy::set_layout).
  void set_communicator(Communicator* communicator) { communicator_ = communicator; }
  const Bound& bound() const { return bound_; }
  // How often the estimated natural direction fell back to g (g^T F^-1 g < 0).
  int natural_fallbacks() const { return natural_fallbacks_; }

  std::size_t dimension() const override;
  // n = g, or the CG solution of (sum_i wtilde_i g_i g_i^T + damping I) n = g.
  void direction(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& out) override;
  const Eigen::VectorXd& last_log_weights() const override { return log_weights_; }

 protected:
  bool compute(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) override;

 private:
  // Forward + per-episode log-weights; with `divergence`, also the per-step divergences
  // (with their gradients unless Derivatives::value_only) and their per-episode sums, gathered
  // over the ranks with the log-weights in one message.
  void log_weights_at(const Eigen::VectorXd& x, const Derivatives* divergence = nullptr);
  void fisher_product(const Eigen::VectorXd& v, Eigen::VectorXd& out);
  // all.col(i) for every episode i from this rank's columns `local` (one per local episode).
  void gather_episodes(const Eigen::MatrixXd& local, Eigen::MatrixXd& all);

  ParallelPolicy policy_;
  Divergence& divergence_;
  PoisSettings settings_;
  Bound bound_;
  const Batch* batch_ = nullptr;
  Eigen::Index action_dim_ = 0;
  int natural_fallbacks_ = 0;
  Communicator* communicator_ = nullptr;
  std::size_t first_ = 0, last_ = 0;             // this rank's episodes
  Eigen::Index first_column_ = 0, columns_ = 0;  // and their steps
  Eigen::MatrixXd local_values_, gathered_;      // per local episode, and all of them
  Eigen::MatrixXd local_scores_;                 // P x local episodes
  std::vector<double> send_, receive_;
  std::vector<std::size_t> counts_;
  std::vector<std::size_t> local_offsets_;

  Eigen::VectorXd values_;                                        // f_i
  Eigen::MatrixXd behavioural_dist_;                              // 2A x T, pi_theta at each visited state
  Eigen::VectorXd log_behavioural_;                               // T: log pi_theta(a_t|s_t)
  Eigen::MatrixXd target_dist_, divergence_gradient_, upstream_;  // 2A x T
  Eigen::VectorXd step_divergence_;                               // T
  Eigen::VectorXd log_weights_, coefficients_, total_coefficients_, episode_divergence_,
      divergence_share_;  // N
  // Natural gradient: per-episode score vectors g_i (P x N), normalised weights, CG work.
  Eigen::MatrixXd scores_;
  Eigen::VectorXd normalized_, cg_r_, cg_p_, cg_q_, cg_tmp_;
};

// Spec section 5 on pois::Algorithm. Options: see pois_settings.hpp.
class APois final : public Algorithm {
 public:
  static const SettingsSchema<PoisSettings>& settings_schema();
  static AlgorithmSpec spec();
  APois(const Params& settings, const AlgorithmComponents& components);
  APois(const PoisSettings& settings, const AlgorithmComponents& components);

  Behaviour behaviour() const override { return Behaviour::action_based; }
  const Eigen::VectorXd& parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& x) override;
  IterationReport update(const Batch& batch) override;
  bool distribute(Communicator* communicator) override;

 private:
  PoisSettings settings_;
  AlgorithmComponents components_;
  APoisSurrogate surrogate_;
  Eigen::VectorXd theta_;
};

}  // namespace pois
