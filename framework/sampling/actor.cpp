#include "sampling/actor.hpp"

#include <algorithm>

#include "pois/gaussian.hpp"

namespace pois {

ActionPolicyActor::ActionPolicyActor(std::shared_ptr<ActionPolicy> policy, std::size_t action_dim,
                                     std::size_t lanes)
    : policy_(std::move(policy)),
      distribution_(2 * static_cast<Eigen::Index>(action_dim), static_cast<Eigen::Index>(lanes)) {}

void ActionPolicyActor::act(const Eigen::Ref<const Eigen::MatrixXd>& observations, Rng* rngs,
                            Eigen::Ref<Eigen::MatrixXd> actions) {
  policy_->forward(theta_, observations, distribution_);
  const Eigen::Index a = actions.rows();
  for (Eigen::Index k = 0; k < actions.cols(); ++k)
    gaussian::sample(distribution_.col(k).data(), a, rngs[k], actions.col(k).data());
}

ControllerActor::ControllerActor(std::shared_ptr<Controller> controller,
                                 std::shared_ptr<ParameterDistribution> hyperpolicy, std::size_t lanes)
    : controller_(std::move(controller)),
      hyperpolicy_(std::move(hyperpolicy)),
      thetas_(static_cast<Eigen::Index>(controller_->parameter_count()), static_cast<Eigen::Index>(lanes)) {
  thetas_.setZero();
  mean_.setZero(thetas_.rows());
}

void ControllerActor::begin_episode(std::size_t lane, Rng& rng, double* episode_parameters, bool mirror) {
  auto theta = thetas_.col(static_cast<Eigen::Index>(lane));
  hyperpolicy_->sample(rho_, rng, theta);
  if (mirror) {
    hyperpolicy_->mean(rho_, mean_);
    theta = 2.0 * mean_ - theta;
  }
  std::copy(theta.data(), theta.data() + theta.size(), episode_parameters);
}

void ControllerActor::act(const Eigen::Ref<const Eigen::MatrixXd>& observations, Rng*,
                          Eigen::Ref<Eigen::MatrixXd> actions) {
  controller_->act(thetas_, observations, actions);
}

}  // namespace pois
