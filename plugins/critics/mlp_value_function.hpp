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
// A fit, as rounds (pois/value_function.hpp): the first fit draws the weights from its rng
// (normc, std 1, zero biases: ppo1's initializer) in begin_fit. With either normalisation
// on, two rounds over every column give the batch's moments of observations and targets
// (the sums, then the sums of squares about the batch mean: the two passes of a two-pass
// variance) and update the running moments. Then `epochs` passes, each over a fresh
// permutation (from the same rng) cut into floor(T / minibatch) minibatches (the remainder
// is dropped, as in baselines' Dataset.iterate_once; at least one batch): one round per
// minibatch sums the squared error's gradient over its columns, and finish_round takes
// one Adam step on the mean (the sum / the minibatch's size). Adam's moments persist
// across fits (ppo1 keeps one optimiser). Before the first fit V = 0.
class MlpValueFunction final : public ValueFunction {
 public:
  MlpValueFunction(const Params& params, const Context& context);
  static ParamSchema schema();

  void begin_fit(Eigen::Index columns_total, Rng& rng) override;
  bool next_round(FitRound& round) override;
  void add_partial(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                   const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                   const Eigen::Ref<const Eigen::VectorXd>& targets,
                   Eigen::Ref<Eigen::VectorXd> out) override;
  void finish_round(const Eigen::Ref<const Eigen::VectorXd>& sum) override;
  void predict(const Eigen::Ref<const Eigen::MatrixXd>& observations,
               const Eigen::Ref<const Eigen::VectorXd>& time_steps,
               Eigen::Ref<Eigen::VectorXd> values) override;
  // [fitted (0/1); Adam steps; weights; Adam m; Adam v; input moments; target moments].
  // Between fits only: a fit in progress is not part of it.
  Eigen::VectorXd state() const override;
  void restore(const Eigen::Ref<const Eigen::VectorXd>& state) override;

  // The network's inputs for these columns (as fit and predict build them), the network
  // and the training loss with its gradient: (1/n) sum_k (net(x_k) - z_k)^2 over the
  // columns of `inputs` against normalised targets `z`; `gradient` is overwritten. A
  // minibatch round's partial is n times this gradient over the block's columns.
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

  // Where a fit is: its moment rounds, then its minibatch rounds.
  enum class Stage { idle, means, squares, minibatches };

  void initialize(Rng& rng);
  void update_target_moments(double count, double batch_mean, double batch_variance);
  double target_std() const;
  void adam_step();
  // gradient += d/dw sum_k (net_w(x_k) - z_k)^2 (unnormalised); returns the sum of squares.
  double add_squared_error(const double* weights, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                           const Eigen::Ref<const Eigen::VectorXd>& z, double* gradient);
  Eigen::Index moments_size() const { return obs_dim_ + 1; }

  Eigen::Index obs_dim_, input_dim_;
  double learning_rate_, adam_epsilon_, observation_clip_, time_scale_;
  std::int64_t epochs_, minibatch_;
  bool normalize_observations_, normalize_targets_, time_input_;
  gaussian_plugin::Mlp net_;

  bool fitted_ = false;
  double adam_steps_ = 0.0;
  Eigen::VectorXd theta_, m_, v_, gradient_;
  RunningMoments input_moments_, target_moments_;

  // The fit in progress.
  Stage stage_ = Stage::idle;
  bool in_round_ = false;
  Rng* rng_ = nullptr;
  Eigen::Index columns_ = 0, minibatch_size_ = 0, minibatches_ = 0;
  std::int64_t epoch_ = 0;
  Eigen::Index next_minibatch_ = 0;
  Eigen::VectorXd batch_mean_;  // observations' then targets' means of the batch
  std::vector<Eigen::Index> order_;

  // A moment round's partial (Eigen's storage: aligned to EIGEN_MAX_ALIGN_BYTES wherever
  // the heap puts it, so its row sums round the same way every run).
  Eigen::VectorXd moments_partial_;
  // Scratch, grow-only: a block's inputs and normalised targets, a predict chunk.
  Eigen::MatrixXd block_inputs_, chunk_inputs_;
  Eigen::VectorXd block_z_;
  Eigen::MatrixXd outputs_;
  // add_squared_error's, grow-only: each layer's activations, deltas, a block's gradient.
  std::vector<Eigen::MatrixXd> activations_;
  Eigen::MatrixXd delta_, delta_below_;
  Eigen::VectorXd block_gradient_;
};

}  // namespace pois::critics_plugin
