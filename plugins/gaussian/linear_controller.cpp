#include "linear_controller.hpp"

#include <algorithm>
#include <stdexcept>

namespace pois::gaussian_plugin {

ParamSchema LinearController::schema() {
  return ParamSchema()
      .boolean("bias", true, "add a bias b to W s")
      .real("clip", 0.0, "clip observations to [-clip, clip] first (0: no clipping)")
      .at_least(0.0)
      .real("initial_weights_std", 0.0, "std of the initial weights and bias (0: zeros)")
      .at_least(0.0);
}

LinearController::LinearController(const Params& params, const Context& context)
    : obs_dim_(static_cast<Eigen::Index>(context.observation_space.dim())),
      act_dim_(static_cast<Eigen::Index>(context.action_space.dim())),
      bias_(params.boolean("bias")),
      clip_(params.real("clip")),
      initial_weights_std_(params.real("initial_weights_std")) {
  if (obs_dim_ == 0 || act_dim_ == 0)
    throw std::invalid_argument("linear-controller needs non-empty observation and action spaces");
}

std::size_t LinearController::parameter_count() const {
  return static_cast<std::size_t>(act_dim_ * obs_dim_ + (bias_ ? act_dim_ : 0));
}

Eigen::VectorXd LinearController::initial_parameters(Rng& rng) const {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(parameter_count()));
  if (initial_weights_std_ > 0.0)
    for (Eigen::Index i = 0; i < theta.size(); ++i) theta(i) = initial_weights_std_ * rng.normal();
  return theta;
}

void LinearController::act(const Eigen::Ref<const Eigen::MatrixXd>& params,
                           const Eigen::Ref<const Eigen::MatrixXd>& observations,
                           Eigen::Ref<Eigen::MatrixXd> actions) {
  const Eigen::Index lanes = observations.cols(), na = act_dim_, ns = obs_dim_;
  const Eigen::Index ps = params.outerStride(), os = observations.outerStride(), as = actions.outerStride();
  const double* w = params.data();
  const double* s = observations.data();
  double* a = actions.data();
  // The common scalar-action case without clipping is a dot product per lane; this is
  // the innermost call of parameter-based sampling.
  if (na == 1 && clip_ <= 0.0) {
    for (Eigen::Index k = 0; k < lanes; ++k, w += ps, s += os, a += as) {
      double acc = bias_ ? w[ns] : 0.0;
      for (Eigen::Index j = 0; j < ns; ++j) acc += w[j] * s[j];
      a[0] = acc;
    }
    return;
  }
  for (Eigen::Index k = 0; k < lanes; ++k, w += ps, s += os, a += as) {
    if (bias_)
      for (Eigen::Index i = 0; i < na; ++i) a[i] = w[na * ns + i];
    else
      for (Eigen::Index i = 0; i < na; ++i) a[i] = 0.0;
    for (Eigen::Index j = 0; j < ns; ++j) {
      const double sj = clip_ > 0.0 ? std::clamp(s[j], -clip_, clip_) : s[j];
      const double* wj = w + na * j;
      for (Eigen::Index i = 0; i < na; ++i) a[i] += wj[i] * sj;
    }
  }
}

}  // namespace pois::gaussian_plugin
