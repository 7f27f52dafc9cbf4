#include "mlp_controller.hpp"

#include <algorithm>
#include <stdexcept>

namespace pois::gaussian_plugin {

ParamSchema MlpController::schema() {
  return ParamSchema()
      .real_list("hidden", {100.0, 50.0, 25.0}, "hidden layer sizes (positive integers), input to output")
      .range(1.0, 1e5)
      .choice("activation", "tanh", {"tanh", "relu", "identity"}, "activation of the hidden layers")
      .real("clip", 0.0, "clip observations to [-clip, clip] first (0: no clipping)")
      .at_least(0.0);
}

MlpController::MlpController(const Params& params, const Context& context)
    : obs_dim_(static_cast<Eigen::Index>(context.observation_space.dim())),
      act_dim_(static_cast<Eigen::Index>(context.action_space.dim())),
      clip_(params.real("clip")) {
  if (obs_dim_ == 0 || act_dim_ == 0)
    throw std::invalid_argument("mlp-controller needs non-empty observation and action spaces");
  network_ =
      Mlp(static_cast<std::size_t>(obs_dim_), Mlp::parse_hidden(params.real_list("hidden"), "mlp-controller"),
          static_cast<std::size_t>(act_dim_), parse_activation(params.string("activation")));
  input_.resize(obs_dim_);
  output_.resize(act_dim_);
}

std::size_t MlpController::parameter_count() const {
  return network_.parameter_count();
}

Eigen::VectorXd MlpController::initial_parameters(Rng& rng) const {
  Eigen::VectorXd theta(static_cast<Eigen::Index>(parameter_count()));
  network_.initialize(rng, theta.data());
  return theta;
}

void MlpController::act(const Eigen::Ref<const Eigen::MatrixXd>& params,
                        const Eigen::Ref<const Eigen::MatrixXd>& observations,
                        Eigen::Ref<Eigen::MatrixXd> actions) {
  const bool clip = clip_ > 0.0;
  for (Eigen::Index k = 0; k < observations.cols(); ++k) {
    for (Eigen::Index j = 0; j < obs_dim_; ++j) {
      const double s = observations(j, k);
      input_(j) = clip ? std::clamp(s, -clip_, clip_) : s;
    }
    network_.forward_column(params.col(k).data(), input_.data(), output_.data());
    actions.col(k) = output_;
  }
}

std::vector<std::string> MlpController::groupings() const {
  return {"neuron", "layer", "all"};
}

std::vector<std::size_t> MlpController::parameter_groups(std::string_view grouping) const {
  return network_.parameter_groups(grouping);
}

}  // namespace pois::gaussian_plugin
