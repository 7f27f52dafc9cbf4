// Deterministic linear controller a = W clip(s) + b for parameter-based methods.
#pragma once

#include <pois/params.hpp>
#include <pois/policy.hpp>

namespace pois::gaussian_plugin {

// Theta layout (A = action dim, S = observation dim):
//   [0, A*S)        W, column-major A x S (W(a, s) at a + A*s)
//   [A*S, A*S + A)  b, only when bias = true
// clip > 0 clips observations to [-clip, clip] first; clip = 0 uses them as they are.
class LinearController final : public Controller {
 public:
  LinearController(const Params& params, const Context& context);
  static ParamSchema schema();

  std::size_t parameter_count() const override;
  Eigen::VectorXd initial_parameters(Rng& rng) const override;
  // Raw loops over lanes: no temporaries, no allocation.
  void act(const Eigen::Ref<const Eigen::MatrixXd>& params,
           const Eigen::Ref<const Eigen::MatrixXd>& observations,
           Eigen::Ref<Eigen::MatrixXd> actions) override;

 private:
  Eigen::Index obs_dim_, act_dim_;
  bool bias_;
  double clip_, initial_weights_std_;
};

}  // namespace pois::gaussian_plugin
