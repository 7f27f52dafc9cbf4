// Value functions (critics): V(s, t) fitted to a batch of (state, time step, return-to-go),
// then evaluated. Baselines (REINFORCE with baseline = "value", TRPO, PPO) use them for
// advantages. Like policies, an instance may keep scratch buffers: the host never calls
// one instance from two threads at once. Its factory's Context has the observation space.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "pois/component.hpp"
#include "pois/rng.hpp"

namespace pois {

class POIS_INTERFACE ValueFunction : public Component {
 public:
  // Fits to the T columns of `observations` (obs_dim x T), their time steps within their
  // episode (0, 1, ...) and their targets. Called once per batch; `rng` (derived by the
  // host from the seed and the iteration) is the only source of randomness allowed, so a
  // run is reproducible. A fit may start from the previous fit (warm start).
  virtual void fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                   const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                   const Eigen::Ref<const Eigen::VectorXd>& targets, Rng& rng) = 0;
  // values(t) = V(observations.col(t), time_steps(t)); each column from its own inputs only.
  // Before the first fit, the initial state's prediction (for example zero).
  virtual void predict(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                       const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                       Eigen::Ref<Eigen::VectorXd> values) = 0;
  // Everything a later fit or predict depends on, as a flat vector (checkpoints), and its
  // inverse: restore(state()) leaves predictions and future fits unchanged.
  virtual Eigen::VectorXd state() const = 0;
  virtual void restore(const Eigen::Ref<const Eigen::VectorXd>& state) = 0;
};

}  // namespace pois
