// rllab's LinearFeatureBaseline (rllab/baselines/linear_feature_baseline.py).
#pragma once

#include <pois/params.hpp>
#include <pois/value_function.hpp>

namespace pois::critics_plugin {

// V(s, t) = c^T phi(s, t), with (o = s clipped to [-clip, clip], u = t / time_scale)
//   phi = [o; o.^2; u; u^2; u^3; 1]          (2 S + 4 features for S observation dimensions)
// fitted to the targets by ridge regression: reg_coeff, then 10x larger up to 5 attempts,
// until the solve is finite (solve_ridge). rllab: clip 10, time scale 100, reg_coeff 1e-5.
// Before the first fit c = 0, so V = 0 (rllab predicts zeros until fitted).
// state() is c; every fit starts afresh from the batch, as in rllab.
class LinearFeatureBaseline final : public ValueFunction {
 public:
  static constexpr int attempts = 5;

  LinearFeatureBaseline(const Params& params, const Context& context);
  static ParamSchema schema();

  void fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
           const Eigen::Ref<const Eigen::VectorXd>& time_steps,
           const Eigen::Ref<const Eigen::VectorXd>& targets, Rng& rng) override;
  void predict(const Eigen::Ref<const Eigen::MatrixXd>& observations,
               const Eigen::Ref<const Eigen::VectorXd>& time_steps,
               Eigen::Ref<Eigen::VectorXd> values) override;
  Eigen::VectorXd state() const override;
  void restore(const Eigen::Ref<const Eigen::VectorXd>& state) override;

  Eigen::Index feature_count() const { return 2 * obs_dim_ + 4; }
  // The regularisation the last fit settled on (reg_coeff unless it escalated); 0 before.
  double last_regularisation() const { return last_regularisation_; }

 private:
  void features(const double* observation, double time_step, double* phi) const;

  Eigen::Index obs_dim_;
  double reg_coeff_, clip_, time_scale_;
  Eigen::VectorXd coefficients_;
  double last_regularisation_ = 0.0;
  Eigen::VectorXd phi_;     // predict scratch: one column's features
  Eigen::MatrixXd design_;  // fit scratch: features x samples, grow-only
};

}  // namespace pois::critics_plugin
