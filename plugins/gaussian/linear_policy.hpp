// Linear Gaussian action policy pi_theta(a|s) = N(W clip(s) (+ b), diag(sigma^2)).
#pragma once

#include <pois/params.hpp>
#include <pois/policy.hpp>

namespace pois::gaussian_plugin {

// Theta layout (A = action dim, S = observation dim):
//   [0, A*S)            W, column-major A x S (W(a, s) at a + A*s)
//   [A*S, A*S + A)      b, only when bias = true
//   last A entries      log std, state-independent
// The mean uses observations clipped to [-clip, clip] (reference: 5).
class LinearPolicy final : public ActionPolicy {
 public:
  LinearPolicy(const Params& params, const Context& context);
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

 private:
  void clip_into_scratch(const Eigen::Ref<const Eigen::MatrixXd>& observations);

  Eigen::Index obs_dim_, act_dim_;
  bool bias_;
  double clip_, initial_std_, initial_weights_std_;
  Eigen::MatrixXd clipped_;  // scratch: clipped observations, reused across calls
};

}  // namespace pois::gaussian_plugin
