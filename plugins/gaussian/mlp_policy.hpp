// Deep Gaussian action policy pi_theta(a|s) = N(MLP(clip(s)), diag(sigma^2)).
#pragma once

#include <pois/params.hpp>
#include <pois/policy.hpp>

#include "mlp.hpp"

namespace pois::gaussian_plugin {

// Theta layout: the network's parameters (see Mlp: W_0, b_0, W_1, b_1, ...), then the
// A entries of the state-independent log std. Observations are clipped to [-clip, clip]
// before the network; hidden layers use `activation`, the output layer is linear.
// forward() gives each column a result that depends only on that column (see Mlp), so
// actions do not depend on the lane an episode runs in. No allocation once the scratch
// has grown to the widest call.
class MlpPolicy final : public ActionPolicy {
 public:
  MlpPolicy(const Params& params, const Context& context);
  static ParamSchema schema();

  std::string_view family() const override;
  std::size_t parameter_count() const override;
  Eigen::VectorXd initial_parameters(Rng& rng) const override;
  void forward(const Eigen::Ref<const Eigen::VectorXd>& theta,
               const Eigen::Ref<const Eigen::MatrixXd>& observations,
               Eigen::Ref<Eigen::MatrixXd> distribution) override;
  void backward(const Eigen::Ref<const Eigen::VectorXd>& theta,
                const Eigen::Ref<const Eigen::MatrixXd>& observations,
                const Eigen::Ref<const Eigen::MatrixXd>& upstream,
                Eigen::Ref<Eigen::VectorXd> gradient) override;

  const Mlp& network() const { return network_; }

 private:
  void clip_into_scratch(const Eigen::Ref<const Eigen::MatrixXd>& observations);

  Eigen::Index obs_dim_, act_dim_;
  double clip_, initial_std_;
  Mlp network_;
  Eigen::MatrixXd clipped_, mean_;  // scratch, grow-only
  Eigen::VectorXd forward_theta_;   // theta of the last forward pass (its activations are kept)
  bool forward_valid_ = false;
};

}  // namespace pois::gaussian_plugin
