#include "mlp_policy.hpp"

#include <cmath>
#include <pois/component.hpp>
#include <stdexcept>

namespace pois::gaussian_plugin {

ParamSchema MlpPolicy::schema() {
  return ParamSchema()
      .real_list("hidden", {100.0, 50.0, 25.0}, "hidden layer sizes (positive integers), input to output")
      .range(1.0, 1e5)
      .choice("activation", "tanh", {"tanh", "relu", "identity"}, "activation of the hidden layers")
      .real("clip", 5.0, "observations are clipped to [-clip, clip] before the network")
      .greater_than(0.0)
      .real("initial_std", 1.0, "initial standard deviation of every action dimension")
      .greater_than(0.0);
}

MlpPolicy::MlpPolicy(const Params& params, const Context& context)
    : obs_dim_(static_cast<Eigen::Index>(context.observation_space.dim())),
      act_dim_(static_cast<Eigen::Index>(context.action_space.dim())),
      clip_(params.real("clip")),
      initial_std_(params.real("initial_std")) {
  if (obs_dim_ == 0 || act_dim_ == 0)
    throw std::invalid_argument("mlp-policy needs non-empty observation and action spaces");
  network_ =
      Mlp(static_cast<std::size_t>(obs_dim_), Mlp::parse_hidden(params.real_list("hidden"), "mlp-policy"),
          static_cast<std::size_t>(act_dim_), parse_activation(params.string("activation")));
}

std::string_view MlpPolicy::family() const {
  return diagonal_gaussian;
}

std::size_t MlpPolicy::parameter_count() const {
  return network_.parameter_count() + static_cast<std::size_t>(act_dim_);
}

Eigen::VectorXd MlpPolicy::initial_parameters(Rng& rng) const {
  Eigen::VectorXd theta(static_cast<Eigen::Index>(parameter_count()));
  network_.initialize(rng, theta.data());
  theta.tail(act_dim_).setConstant(std::log(initial_std_));
  return theta;
}

void MlpPolicy::clip_into_scratch(const Eigen::Ref<const Eigen::MatrixXd>& observations) {
  if (observations.rows() != obs_dim_)
    throw std::invalid_argument("mlp-policy: observations have the wrong number of rows");
  if (clipped_.cols() < observations.cols()) {
    clipped_.resize(obs_dim_, observations.cols());
    mean_.resize(act_dim_, observations.cols());
  }
  clipped_.leftCols(observations.cols()) = observations.cwiseMax(-clip_).cwiseMin(clip_);
}

void MlpPolicy::forward(const Eigen::Ref<const Eigen::VectorXd>& theta,
                        const Eigen::Ref<const Eigen::MatrixXd>& observations,
                        Eigen::Ref<Eigen::MatrixXd> distribution) {
  const Eigen::Index t = observations.cols();
  if (theta.size() != static_cast<Eigen::Index>(parameter_count()) || distribution.cols() != t ||
      distribution.rows() != 2 * act_dim_)
    throw std::invalid_argument("mlp-policy: forward() got arguments of the wrong shape");
  clip_into_scratch(observations);
  // The network writes a contiguous A x T block; the distribution's mean rows are a
  // strided view of it, so go through mean_.
  network_.forward(theta.data(), clipped_.leftCols(t), mean_.leftCols(t));
  forward_theta_ = theta;  // same size every call: no allocation after the first
  forward_valid_ = true;
  distribution.topRows(act_dim_) = mean_.leftCols(t);
  distribution.bottomRows(act_dim_).colwise() = theta.tail(act_dim_);
}

void MlpPolicy::backward(const Eigen::Ref<const Eigen::VectorXd>& theta,
                         const Eigen::Ref<const Eigen::MatrixXd>& observations,
                         const Eigen::Ref<const Eigen::MatrixXd>& upstream,
                         Eigen::Ref<Eigen::VectorXd> gradient) {
  const Eigen::Index t = observations.cols();
  if (theta.size() != static_cast<Eigen::Index>(parameter_count()) || observations.rows() != obs_dim_ ||
      upstream.cols() != t || upstream.rows() != 2 * act_dim_ ||
      gradient.size() != static_cast<Eigen::Index>(parameter_count()))
    throw std::invalid_argument("mlp-policy: backward() got arguments of the wrong shape");
  // The offline phase calls backward() right after forward() at the same point: the
  // network's activations are then still those of this theta and these states (checked
  // exactly, at a cost of O(T S) against O(T P) for a forward pass).
  const bool cached = forward_valid_ && clipped_.cols() >= t && network_.width() == t &&
                      forward_theta_ == theta &&
                      observations.cwiseMax(-clip_).cwiseMin(clip_) == clipped_.leftCols(t);
  if (!cached) {
    clip_into_scratch(observations);
    network_.forward(theta.data(), clipped_.leftCols(t), mean_.leftCols(t));
    forward_theta_ = theta;
    forward_valid_ = true;
  }
  network_.backward(theta.data(), clipped_.leftCols(t), upstream.topRows(act_dim_), gradient.data());
  gradient.tail(act_dim_) += upstream.bottomRows(act_dim_).rowwise().sum();
}

}  // namespace pois::gaussian_plugin
