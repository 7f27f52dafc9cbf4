// Deterministic deep controller a = MLP(s) for parameter-based methods (P-POIS, N-POIS).
#pragma once

#include <pois/params.hpp>
#include <pois/policy.hpp>

#include "mlp.hpp"

namespace pois::gaussian_plugin {

// Theta layout: the network's parameters (see Mlp). clip > 0 clips observations first.
// act() evaluates each lane with its own parameter column through Mlp::forward_column,
// as lane 0 of a one-packet batch of the network's kernel, so a lane's action never depends
// on the other lanes.
// Parameter groups (for N-POIS): "neuron", "layer", "all" (see Mlp::parameter_groups).
class MlpController final : public Controller {
 public:
  MlpController(const Params& params, const Context& context);
  static ParamSchema schema();

  std::size_t parameter_count() const override;
  Eigen::VectorXd initial_parameters(Rng& rng) const override;
  void act(const Eigen::Ref<const Eigen::MatrixXd>& params,
           const Eigen::Ref<const Eigen::MatrixXd>& observations,
           Eigen::Ref<Eigen::MatrixXd> actions) override;
  std::vector<std::string> groupings() const override;
  std::vector<std::size_t> parameter_groups(std::string_view grouping) const override;

  Mlp& network() { return network_; }

 private:
  Eigen::Index obs_dim_, act_dim_;
  double clip_;
  Mlp network_;
  Eigen::VectorXd input_, output_;  // one lane's clipped observation and action
};

}  // namespace pois::gaussian_plugin
