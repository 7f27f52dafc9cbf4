// Policies. Parameters are flat vectors owned by the caller and passed to every call, so
// the offline phase can evaluate any candidate without mutating the policy. An instance
// may keep scratch buffers: the host never calls one instance from two threads at once,
// and gives each sampling thread, and each chunk of an A-POIS batch, its own instance.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "pois/component.hpp"
#include "pois/rng.hpp"

namespace pois {

// Stochastic, differentiable action policy pi_theta(a|s) of a distribution family.
// The host samples, evaluates log-densities and their gradients from the family's
// distribution parameters (see pois/gaussian.hpp), so a policy only maps states to
// distribution parameters and back-propagates through that map.
class POIS_INTERFACE ActionPolicy : public Component {
 public:
  virtual std::string_view family() const = 0;
  virtual std::size_t parameter_count() const = 0;
  virtual Eigen::VectorXd initial_parameters(Rng& rng) const = 0;
  // Rows of `distribution` per column t of `observations` (obs_dim x T); for
  // diagonal-gaussian: rows [0, A) the mean, rows [A, 2A) the log std.
  virtual void forward(const Eigen::Ref<const Eigen::VectorXd>& theta,
                       const Eigen::Ref<const Eigen::MatrixXd>& observations,
                       Eigen::Ref<Eigen::MatrixXd> distribution) = 0;
  // Adds sum_t (d distribution_t / d theta)^T upstream_t to `gradient`.
  virtual void backward(const Eigen::Ref<const Eigen::VectorXd>& theta,
                        const Eigen::Ref<const Eigen::MatrixXd>& observations,
                        const Eigen::Ref<const Eigen::MatrixXd>& upstream,
                        Eigen::Ref<Eigen::VectorXd> gradient) = 0;
};

// Deterministic controller a = u_theta(s), evaluated for a lane of states, each with its
// own parameter vector (P-POIS samples one per episode).
class POIS_INTERFACE Controller : public Component {
 public:
  virtual std::size_t parameter_count() const = 0;
  virtual Eigen::VectorXd initial_parameters(Rng& rng) const = 0;
  // actions.col(k) = u_{params.col(k)}(observations.col(k)). Must not allocate.
  virtual void act(const Eigen::Ref<const Eigen::MatrixXd>& params,
                   const Eigen::Ref<const Eigen::MatrixXd>& observations,
                   Eigen::Ref<Eigen::MatrixXd> actions) = 0;

  // Groupings of the parameters for grouped methods (N-POIS learns each group with its
  // own hyperpolicy block, weights and bound), e.g. "neuron", "layer"; "all" is one group.
  virtual std::vector<std::string> groupings() const { return {"all"}; }
  // group(j) in [0, G) for each parameter j (every group non-empty), for a name listed by
  // groupings(); empty for any other name.
  virtual std::vector<std::size_t> parameter_groups(std::string_view grouping) const {
    if (grouping != "all") return {};
    return std::vector<std::size_t>(parameter_count(), 0);
  }
};

}  // namespace pois
