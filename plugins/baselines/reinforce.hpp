// REINFORCE and G(PO)MDP (thesis 3.3; Williams 1992, Baxter and Bartlett 2001): the
// likelihood-ratio gradient of J = E[sum_t gamma^t r_t] of a diagonal-gaussian action
// policy, one step per batch through the [step] slot. With per-step scores
// s_t = grad log pi_theta(a_t|s_t):
//   reinforce: g = 1/N sum_i (sum_t s_t) (R_i - b)
//   gpomdp:    g = 1/N sum_i sum_{t<H'} (sum_{k<=t} s_k) (gamma^t r_t - b_t)
// with H' the longest episode of the batch and ended episodes padded with zero reward
// (an absorbing state), which keeps every baseline b_t of t alone unbiased. Baselines:
//   optimal  the per-component variance minimiser, b_j = E[S_j^2 R] / E[S_j^2] (reinforce)
//            and b_{t,j} = E[(sum_{k<=t} s_k)_j^2 gamma^t r_t] / E[(sum_{k<=t} s_k)_j^2] (gpomdp)
//   mean     the batch mean of R (reinforce), of gamma^t r_t (gpomdp)
// Both are estimated leaving out the episode they are subtracted from (its antithetic pair
// for symmetric PGPE): a baseline estimated on the episode itself correlates with its score
// and biases the estimate by O(1/N), about 12% at N = 50 on the LQG of the tests.
//   none
//   value    the [value_function] critic: gpomdp in reward-to-go form,
//            g = 1/N sum_i sum_t s_t gamma^t (G_t - V(s_t, t)); reinforce with b_i = V(s_0, 0).
//            V is the fit of the previous batches (rllab's order), refitted after on G_t.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "pois/algorithm.hpp"
#include "pois/algorithms/block_sums.hpp"
#include "pois/algorithms/parallel_policy.hpp"
#include "pois/batch_layout.hpp"
#include "pois/settings.hpp"

namespace pois {

enum class GradientEstimator { reinforce, gpomdp };
enum class BaselineKind { optimal, mean, none, value };

struct ReinforceSettings {
  GradientEstimator estimator = GradientEstimator::gpomdp;
  BaselineKind baseline = BaselineKind::optimal;
};

// The gradient estimate of the batch (collected at theta), without any step: exposed for
// the tests against closed forms. Every sum over the batch is a sum of per-block partials
// (distributed/batch_layout.hpp) added in block order, each partial computed from its
// block's steps alone, so the estimate is the same bits for any number of ranks and
// threads. In a distributed run (set_communicator) it reads only this rank's episodes'
// steps (Batch::local_first, local_end) and the ranks exchange only those sums:
//   optimal baseline, reinforce: [sum_i a_i; sum_i |a_i|], then [the sums without a
//                                dominating term], for a = (S^2 R, S^2): 4P, 2P doubles;
//                                then g: P doubles
//   optimal baseline, gpomdp:    the same per time step t < H': 4 P H', 2 P H', then P
//   mean baseline:               the same for a = gamma^t r_t per t < H' (gpomdp: 2 H',
//                                H') or a = R_i (reinforce: 2, 1), then P
//   none, value:                 g (P), from one backward pass weighted per step
// (S_i: episode i's summed scores; per-episode returns are on every rank already). The
// leave-one-out sums stay exact leave-one-out: see leave_one_out_sums.
class PolicyGradientEstimator {
 public:
  PolicyGradientEstimator(ActionPolicy& policy, const ReinforceSettings& settings, double gamma,
                          ParallelPolicy::Factory make_policy = {}, WorkerPool* pool = nullptr);
  // The ranks of a distributed run whose batches keep each rank's steps (null: one process).
  void set_communicator(Communicator* communicator) { communicator_ = communicator; }
  // `values`: V at this rank's columns (baseline = value only, else ignored).
  void estimate(const Eigen::VectorXd& theta, const Batch& batch, const Eigen::VectorXd* values,
                Eigen::VectorXd& gradient);

 private:
  // out (length `length`, zero on entry) += the summand over episodes [first, end), one block.
  using BlockPartial =
      std::function<void(std::size_t first, std::size_t end, Eigen::Ref<Eigen::VectorXd> out)>;
  // acc = the blocks' partials added in block order over every rank, on every rank.
  void sum_blocks(const Batch& batch, Eigen::Index length, const BlockPartial& partial, Eigen::VectorXd& acc);
  // Baselines that do not depend on the scores: g = sum_t weight_t s_t, one backward pass.
  void weighted_steps(const Eigen::VectorXd& theta, const Batch& batch, const Eigen::VectorXd* values,
                      Eigen::VectorXd& g);
  void reinforce_optimal(const Eigen::VectorXd& theta, const Batch& batch, Eigen::VectorXd& g);
  void gpomdp_optimal(const Eigen::VectorXd& theta, const Batch& batch, Eigen::VectorXd& g);
  // Leave-one-out sums over the episodes: terms(i, visit) calls visit(q, a_{i,q}) for the
  // cells q < `cells` of episode i, then leave_out(q, a_{i,q}) = sum_{k != i} a_{k,q}. The
  // total minus a_{i,q} errs by about eps (|total| + |a_{i,q}|), within 7 eps sum_{k != i}
  // |a_{k,q}| (the sum's own conditioning) unless a_{i,q} dominates the cell (|a| > 3/4 of
  // sum |a|, one term at most): that term gets the sum of the others from a second round
  // instead. Rounds: [sum a; sum |a|] (2 cells), then that sum (cells).
  template <class Terms>
  void leave_one_out_sums(const Batch& batch, Eigen::Index cells, const Terms& terms);
  bool dominates(Eigen::Index q, double a) const { return std::abs(a) > 0.75 * totals_(cells_ + q); }
  double leave_out(Eigen::Index q, double a) const { return dominates(q, a) ? rest_(q) : totals_(q) - a; }
  // upstream_ = d log pi / d dist at this rank's columns, times weights_ (or 1).
  void upstream(const Batch& batch, bool weighted);

  ReinforceSettings settings_;
  double gamma_;
  ParallelPolicy policy_;
  WorkerPool* pool_;
  Communicator* communicator_ = nullptr;
  BatchLayout layout_;
  Eigen::Index first_column_ = 0, end_column_ = 0;    // this rank's columns
  std::size_t longest_ = 0;                           // H': the batch's longest episode
  Eigen::MatrixXd distribution_, upstream_, scores_;  // scores_: P x this rank's steps or episodes
  Eigen::VectorXd weights_, totals_, rest_, to_go_;
  Eigen::Index cells_ = 0;
  std::vector<double> partials_;  // length x local blocks
  std::vector<std::size_t> segments_;
};

class Reinforce final : public Algorithm {
 public:
  static const SettingsSchema<ReinforceSettings>& settings_schema();
  static AlgorithmSpec spec();
  Reinforce(const Params& settings, const AlgorithmComponents& components);
  Reinforce(const ReinforceSettings& settings, const AlgorithmComponents& components);

  Behaviour behaviour() const override { return Behaviour::action_based; }
  const Eigen::VectorXd& parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& x) override;
  IterationReport update(const Batch& batch) override;
  // Each rank's steps stay on it: the estimate exchanges only block sums.
  bool distribute(Communicator* communicator) override;
  // [updates; step-rule state size; step-rule state; value-function state].
  Eigen::VectorXd state() const override;
  void restore(const Eigen::VectorXd& state) override;

 private:
  ReinforceSettings settings_;
  AlgorithmComponents components_;
  PolicyGradientEstimator estimator_;
  Communicator* communicator_ = nullptr;
  BlockSums critic_sums_;  // the critic's predictions and fit rounds
  Eigen::VectorXd theta_, gradient_, time_steps_, values_, targets_;
  std::uint64_t updates_ = 0;
};

}  // namespace pois
