#include "linear_policy.hpp"

#include <cmath>
#include <pois/component.hpp>
#include <stdexcept>

namespace pois::gaussian_plugin {

ParamSchema LinearPolicy::schema() {
  return ParamSchema()
      .boolean("bias", false, "add a learned bias b to the mean")
      .real("clip", 5.0, "observations are clipped to [-clip, clip] before the linear map")
      .greater_than(0.0)
      .real("initial_std", 1.0, "initial standard deviation of every action dimension")
      .greater_than(0.0)
      .real("initial_weights_std", 0.0, "std of the initial weights (0: zero weights)")
      .at_least(0.0);
}

LinearPolicy::LinearPolicy(const Params& params, const Context& context)
    : obs_dim_(static_cast<Eigen::Index>(context.observation_space.dim())),
      act_dim_(static_cast<Eigen::Index>(context.action_space.dim())),
      bias_(params.boolean("bias")),
      clip_(params.real("clip")),
      initial_std_(params.real("initial_std")),
      initial_weights_std_(params.real("initial_weights_std")) {
  if (obs_dim_ == 0 || act_dim_ == 0)
    throw std::invalid_argument("linear-policy needs non-empty observation and action spaces");
}

std::string_view LinearPolicy::family() const {
  return diagonal_gaussian;
}

std::size_t LinearPolicy::parameter_count() const {
  return static_cast<std::size_t>(act_dim_ * obs_dim_ + (bias_ ? act_dim_ : 0) + act_dim_);
}

Eigen::VectorXd LinearPolicy::initial_parameters(Rng& rng) const {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(parameter_count()));
  const Eigen::Index nw = act_dim_ * obs_dim_;
  if (initial_weights_std_ > 0.0)
    for (Eigen::Index i = 0; i < nw; ++i) theta(i) = initial_weights_std_ * rng.normal();
  theta.tail(act_dim_).setConstant(std::log(initial_std_));
  return theta;
}

void LinearPolicy::clip_into_scratch(const Eigen::Ref<const Eigen::MatrixXd>& observations) {
  if (observations.rows() != obs_dim_)
    throw std::invalid_argument("linear-policy: observations have the wrong number of rows");
  // The scratch only grows: calls on blocks of different widths (per-episode backward
  // passes) reuse the same storage.
  if (clipped_.cols() < observations.cols()) clipped_.resize(obs_dim_, observations.cols());
  clipped_.leftCols(observations.cols()) = observations.cwiseMax(-clip_).cwiseMin(clip_);
}

void LinearPolicy::forward(const Eigen::Ref<const Eigen::VectorXd>& theta,
                           const Eigen::Ref<const Eigen::MatrixXd>& observations,
                           Eigen::Ref<Eigen::MatrixXd> distribution) {
  clip_into_scratch(observations);
  // Every column with the same operations in the same order: Eigen's product kernels
  // round differently for different numbers of columns, and a state's action
  // distribution must not depend on how many sampling lanes are evaluated together.
  const double* w = theta.data();
  const double* b = theta.data() + act_dim_ * obs_dim_;
  for (Eigen::Index k = 0; k < observations.cols(); ++k) {
    const double* s = clipped_.col(k).data();
    for (Eigen::Index i = 0; i < act_dim_; ++i) {
      double m = 0.0;
      for (Eigen::Index j = 0; j < obs_dim_; ++j) m += w[i + act_dim_ * j] * s[j];
      distribution(i, k) = bias_ ? m + b[i] : m;
    }
  }
  distribution.bottomRows(act_dim_).colwise() = theta.tail(act_dim_);
}

void LinearPolicy::backward(const Eigen::Ref<const Eigen::VectorXd>& /*theta*/,
                            const Eigen::Ref<const Eigen::MatrixXd>& observations,
                            const Eigen::Ref<const Eigen::MatrixXd>& upstream,
                            Eigen::Ref<Eigen::VectorXd> gradient) {
  clip_into_scratch(observations);
  Eigen::Map<Eigen::MatrixXd> gw(gradient.data(), act_dim_, obs_dim_);
  gw.noalias() += upstream.topRows(act_dim_) * clipped_.leftCols(observations.cols()).transpose();
  if (bias_) gradient.segment(act_dim_ * obs_dim_, act_dim_) += upstream.topRows(act_dim_).rowwise().sum();
  gradient.tail(act_dim_) += upstream.bottomRows(act_dim_).rowwise().sum();
}

}  // namespace pois::gaussian_plugin
