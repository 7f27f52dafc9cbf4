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
#include <memory>

#include "algorithms/algorithm.hpp"
#include "algorithms/shared/parallel_policy.hpp"

namespace pois {

enum class GradientEstimator { reinforce, gpomdp };
enum class BaselineKind { optimal, mean, none, value };

struct ReinforceSettings {
  GradientEstimator estimator = GradientEstimator::gpomdp;
  BaselineKind baseline = BaselineKind::optimal;
};

ParamSchema reinforce_schema();

// out.col(i) = the baseline (`optimal` or `mean`; zero for the others) for episode i's
// scores.col(i) and values(i), estimated on the episodes outside i's group of `group`
// consecutive episodes (1: itself; 2: its antithetic pair).
void leave_out_baselines(BaselineKind kind, const Eigen::MatrixXd& scores, const Eigen::VectorXd& values,
                         Eigen::Index group, Eigen::MatrixXd& out);
ReinforceSettings read_reinforce_settings(const Params& params);

// The gradient estimate of the batch (collected at theta), without any step: exposed for
// the tests against closed forms.
class PolicyGradientEstimator {
 public:
  PolicyGradientEstimator(ActionPolicy& policy, const ReinforceSettings& settings, double gamma,
                          ParallelPolicy::Factory make_policy = {}, WorkerPool* pool = nullptr);
  // `values`: V at every column (baseline = value only, else ignored).
  void estimate(const Eigen::VectorXd& theta, const Batch& batch, const Eigen::VectorXd* values,
                Eigen::VectorXd& gradient);

 private:
  ReinforceSettings settings_;
  double gamma_;
  ParallelPolicy policy_;
  Eigen::MatrixXd distribution_, upstream_, scores_;  // scores_: P x T per-step scores
  Eigen::MatrixXd baselines_;                         // P x N
  std::vector<std::size_t> unit_segments_;
};

class Reinforce final : public Algorithm {
 public:
  Reinforce(const ReinforceSettings& settings, const AlgorithmComponents& components);

  Behaviour behaviour() const override { return Behaviour::action_based; }
  const Eigen::VectorXd& parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& x) override;
  IterationReport update(const Batch& batch) override;
  // [updates; step-rule state size; step-rule state; value-function state].
  Eigen::VectorXd state() const override;
  void restore(const Eigen::VectorXd& state) override;

 private:
  ReinforceSettings settings_;
  AlgorithmComponents components_;
  PolicyGradientEstimator estimator_;
  Eigen::VectorXd theta_, gradient_, time_steps_, values_, targets_;
  std::uint64_t updates_ = 0;
};

}  // namespace pois
