// A neural-network critic: V(s, t) = MLP(normalised s [, t / time_scale]), tanh hidden
// layers and a linear output, trained by Adam on shuffled minibatches (OpenAI baselines'
// ppo1 value function, trained on its own loss).
#pragma once

#include <cstdint>
#include <vector>

#include <pois/params.hpp>
#include <pois/value_function.hpp>

#include "mlp.hpp"
#include "running_moments.hpp"

namespace pois::critics_plugin {

// Inputs: observations standardised by running moments over every fitted batch and clipped
// to [-observation_clip, observation_clip] (ppo1's ob_rms), then t / time_scale when
// time_input = true. Targets: standardised by their own running moments when
// normalize_targets = true; when those move, the output layer is rescaled so that the
// network's predictions are unchanged (the "preserving outputs" half of PopArt, van
// Hasselt et al. 2016), so a fit warm-starts from what the last one learnt.
//
// fit(): the first fit draws the weights from its rng (normc, std 1, zero biases: ppo1's
// initializer); every fit then runs `epochs` passes, each over a fresh permutation (from
// the same rng) cut into floor(T / minibatch) minibatches (the remainder is dropped, as in
// baselines' Dataset.iterate_once; at least one batch), one Adam step per minibatch on the
// mean squared error. Adam's moments persist across fits (ppo1 keeps one optimiser).
// Before the first fit V = 0.
class MlpValueFunction final : public ValueFunction {
 public:
  MlpValueFunction(const Params& params, const Context& context);
  static ParamSchema schema();

  void fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
           const Eigen::Ref<const Eigen::VectorXd>& time_steps,
           const Eigen::Ref<const Eigen::VectorXd>& targets, Rng& rng) override;
  void predict(const Eigen::Ref<const Eigen::MatrixXd>& observations,
               const Eigen::Ref<const Eigen::VectorXd>& time_steps,
               Eigen::Ref<Eigen::VectorXd> values) override;
  // [fitted (0/1); Adam steps; weights; Adam m; Adam v; input moments; target moments].
  Eigen::VectorXd state() const override;
  void restore(const Eigen::Ref<const Eigen::VectorXd>& state) override;

  // The network's inputs for these columns (as fit and predict build them), the network
  // and the training loss with its gradient: (1/n) sum_k (net(x_k) - z_k)^2 over the
  // columns of `inputs` against normalised targets `z`; `gradient` is overwritten.
  Eigen::Index input_dim() const { return input_dim_; }
  void network_inputs(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                      const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                      Eigen::Ref<Eigen::MatrixXd> inputs) const;
  std::size_t parameter_count() const { return net_.parameter_count(); }
  const Eigen::VectorXd& weights() const { return theta_; }
  double loss(const Eigen::Ref<const Eigen::VectorXd>& weights,
              const Eigen::Ref<const Eigen::MatrixXd>& inputs, const Eigen::Ref<const Eigen::VectorXd>& z,
              Eigen::Ref<Eigen::VectorXd> gradient);

 private:
  static constexpr Eigen::Index predict_chunk = 256;

  void initialize(Rng& rng);
  void update_target_moments(const Eigen::Ref<const Eigen::VectorXd>& targets);
  double target_std() const;
  void adam_step();

  Eigen::Index obs_dim_, input_dim_;
  double learning_rate_, adam_epsilon_, observation_clip_, time_scale_;
  std::int64_t epochs_, minibatch_;
  bool normalize_observations_, normalize_targets_, time_input_;
  gaussian_plugin::Mlp net_;

  bool fitted_ = false;
  double adam_steps_ = 0.0;
  Eigen::VectorXd theta_, m_, v_, gradient_;
  RunningMoments input_moments_, target_moments_;

  // Scratch, grow-only: the batch's inputs and normalised targets, a minibatch, a chunk.
  Eigen::MatrixXd inputs_, batch_inputs_, chunk_inputs_;
  Eigen::VectorXd z_, batch_z_;
  Eigen::MatrixXd outputs_;
  std::vector<Eigen::Index> order_;
};

}  // namespace pois::critics_plugin
