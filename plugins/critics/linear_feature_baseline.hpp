// rllab's LinearFeatureBaseline (rllab/baselines/linear_feature_baseline.py).
#pragma once

#include <pois/params.hpp>
#include <pois/value_function.hpp>

namespace pois::critics_plugin {

// V(s, t) = c^T phi(s, t), with (o = s clipped to [-clip, clip], u = t / time_scale)
//   phi = [o; o.^2; u; u^2; u^3; 1]          (2 S + 4 features for S observation dimensions)
// fitted to the targets by ridge regression (the normal equations summed over the batch's
// blocks in one round): reg_coeff, then 10x larger up to 5 attempts,
// until the solve is finite (solve_ridge). rllab: clip 10, time scale 100, reg_coeff 1e-5.
// Before the first fit c = 0, so V = 0 (rllab predicts zeros until fitted).
// state() is c; every fit starts afresh from the batch, as in rllab.
class LinearFeatureBaseline final : public ValueFunction {
 public:
  static constexpr int attempts = 5;

  LinearFeatureBaseline(const Params& params, const Context& context);
  static ParamSchema schema();

  // One round over every column: the normal equations' sums (F F^T's upper triangle and
  // F y), then the ridge solve in finish_round.
  void begin_fit(Eigen::Index columns_total, Rng& rng) override;
  bool next_round(FitRound& round) override;
  void add_partial(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                   const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                   const Eigen::Ref<const Eigen::VectorXd>& targets,
                   Eigen::Ref<Eigen::VectorXd> out) override;
  void finish_round(const Eigen::Ref<const Eigen::VectorXd>& sum) override;
  void predict(const Eigen::Ref<const Eigen::MatrixXd>& observations,
               const Eigen::Ref<const Eigen::VectorXd>& time_steps,
               Eigen::Ref<Eigen::VectorXd> values) override;
  Eigen::VectorXd state() const override;
  void restore(const Eigen::Ref<const Eigen::VectorXd>& state) override;

  Eigen::Index feature_count() const { return 2 * obs_dim_ + 4; }
  // The round's sum: F F^T's upper triangle column by column (d (d + 1) / 2), then F y.
  Eigen::Index sum_size() const { return feature_count() * (feature_count() + 3) / 2; }
  // The regularisation the last fit settled on (reg_coeff unless it escalated); 0 before.
  double last_regularisation() const { return last_regularisation_; }

 private:
  void features(const double* observation, double time_step, double* phi) const;

  Eigen::Index obs_dim_;
  double reg_coeff_, clip_, time_scale_;
  Eigen::VectorXd coefficients_;
  double last_regularisation_ = 0.0;
  Eigen::VectorXd phi_;  // predict scratch: one column's features
  enum class Fit { idle, before_round, in_round, done };
  Fit fit_ = Fit::idle;
  Eigen::MatrixXd design_;  // add_partial scratch: features x samples, grow-only
  Eigen::MatrixXd normal_;  // F F^T of a block, then of the batch
  Eigen::VectorXd rhs_;     // F y of the batch
};

}  // namespace pois::critics_plugin
