// How the sampler chooses actions. One actor per sampling thread, each with its own
// component instances (policies may keep scratch buffers).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>

#include "pois/distribution.hpp"
#include "pois/policy.hpp"
#include "pois/rng.hpp"

namespace pois {

class Actor {
 public:
  virtual ~Actor() = default;
  // Size of the per-episode parameters recorded in Batch::parameters (0: none).
  virtual std::size_t episode_parameter_dim() const = 0;
  // The behavioural parameters of the coming batch.
  virtual void prepare(const Eigen::VectorXd& behavioural) = 0;
  // `lane` starts an episode; `rng` is the episode's parameter stream; writes the
  // episode's parameters (episode_parameter_dim() values) when there are any. `mirror`:
  // use the draw's mirror image about the distribution's mean (symmetric sampling).
  virtual void begin_episode(std::size_t lane, Rng& rng, double* episode_parameters, bool mirror) = 0;
  // actions.col(k) for observations.col(k); rngs[k] is lane k's policy stream.
  virtual void act(const Eigen::Ref<const Eigen::MatrixXd>& observations, Rng* rngs,
                   Eigen::Ref<Eigen::MatrixXd> actions) = 0;
};

// A-POIS: a ~ pi_theta(.|s), diagonal-gaussian family.
class ActionPolicyActor final : public Actor {
 public:
  ActionPolicyActor(std::shared_ptr<ActionPolicy> policy, std::size_t action_dim, std::size_t lanes);
  std::size_t episode_parameter_dim() const override { return 0; }
  void prepare(const Eigen::VectorXd& theta) override { theta_ = theta; }
  void begin_episode(std::size_t, Rng&, double*, bool) override {}
  void act(const Eigen::Ref<const Eigen::MatrixXd>& observations, Rng* rngs,
           Eigen::Ref<Eigen::MatrixXd> actions) override;

 private:
  std::shared_ptr<ActionPolicy> policy_;
  Eigen::VectorXd theta_;
  Eigen::MatrixXd distribution_;  // 2A x lanes
};

// P-POIS: theta_i ~ nu_rho at the start of each episode, then a = u_theta(s).
class ControllerActor final : public Actor {
 public:
  ControllerActor(std::shared_ptr<Controller> controller, std::shared_ptr<ParameterDistribution> hyperpolicy,
                  std::size_t lanes);
  std::size_t episode_parameter_dim() const override { return static_cast<std::size_t>(thetas_.rows()); }
  void prepare(const Eigen::VectorXd& rho) override { rho_ = rho; }
  void begin_episode(std::size_t lane, Rng& rng, double* episode_parameters, bool mirror) override;
  void act(const Eigen::Ref<const Eigen::MatrixXd>& observations, Rng* rngs,
           Eigen::Ref<Eigen::MatrixXd> actions) override;

 private:
  std::shared_ptr<Controller> controller_;
  std::shared_ptr<ParameterDistribution> hyperpolicy_;
  Eigen::VectorXd rho_;
  Eigen::MatrixXd thetas_;  // P x lanes
  Eigen::VectorXd mean_;    // P: the hyperpolicy's mean, for mirrored draws
};

}  // namespace pois
