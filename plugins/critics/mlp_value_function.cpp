#include "mlp_value_function.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "value_function_checks.hpp"
#include "vector_tanh.hpp"

namespace pois::critics_plugin {

namespace {

// tanh in place over `size` contiguous doubles: the gaussian plugin's SIMD tanh (within
// 1.5 ulp), packets then a scalar tail, so the same call gives the same bits.
void apply_tanh(double* x, Eigen::Index size) {
  using Packet = Eigen::internal::packet_traits<double>::type;
  constexpr Eigen::Index width = Eigen::internal::packet_traits<double>::size;
  Eigen::Index i = 0;
  for (; i + width <= size; i += width)
    Eigen::internal::pstoreu(x + i, gaussian_plugin::vector_tanh(Eigen::internal::ploadu<Packet>(x + i)));
  for (; i < size; ++i) x[i] = gaussian_plugin::vector_tanh(x[i]);
}

constexpr double beta1 = 0.9, beta2 = 0.999;   // Adam's (Kingma and Ba) and baselines' defaults
constexpr double prior_count = 1e-2;           // baselines' RunningMeanStd epsilon
constexpr double input_variance_floor = 1e-2;  // ppo1: std = sqrt(max(var, 1e-2))
constexpr double target_variance_floor = 1e-8;
constexpr Eigen::Index product_columns = 8;  // from here one matrix product beats per-column ones

}  // namespace

ParamSchema MlpValueFunction::schema() {
  return ParamSchema()
      .real_list("hidden", {64.0, 64.0}, "tanh hidden layer sizes (OpenAI baselines ppo1 run_mujoco: 64, 64)")
      .at_least(1.0)
      .real("learning_rate", 3e-4, "Adam step size (ppo1 run_mujoco optim_stepsize 3e-4)")
      .greater_than(0.0)
      .integer("epochs", 10, "passes over the batch per fit (ppo1 run_mujoco optim_epochs 10)")
      .range(1, 1e4)
      .integer("minibatch", 64, "samples per Adam step (ppo1 run_mujoco optim_batchsize 64)")
      .range(1, 1e8)
      .real("adam_epsilon", 1e-5, "Adam's epsilon (ppo1 pposgd_simple adam_epsilon 1e-5)")
      .greater_than(0.0)
      .boolean("normalize_observations", true,
               "standardise observations by running moments over all fitted batches (ppo1 ob_rms)")
      .real("observation_clip", 5.0, "standardised observations are clipped to [-clip, clip] (ppo1 5)")
      .greater_than(0.0)
      .boolean("normalize_targets", true,
               "standardise targets by running moments, rescaling the output layer to keep predictions")
      .boolean("time_input", false, "feed t / time_scale to the network too (ppo1: observations only)")
      .real("time_scale", 100.0, "time input scale, as linear-feature's (rllab 100)")
      .greater_than(0.0);
}

MlpValueFunction::MlpValueFunction(const Params& params, const Context& context)
    : obs_dim_(static_cast<Eigen::Index>(context.observation_space.dim())),
      input_dim_(obs_dim_ + (params.boolean("time_input") ? 1 : 0)),
      learning_rate_(params.real("learning_rate")),
      adam_epsilon_(params.real("adam_epsilon")),
      observation_clip_(params.real("observation_clip")),
      time_scale_(params.real("time_scale")),
      epochs_(params.integer("epochs")),
      minibatch_(params.integer("minibatch")),
      normalize_observations_(params.boolean("normalize_observations")),
      normalize_targets_(params.boolean("normalize_targets")),
      time_input_(params.boolean("time_input")) {
  if (obs_dim_ == 0) throw std::invalid_argument("mlp needs a non-empty observation space");
  net_ = gaussian_plugin::Mlp(static_cast<std::size_t>(input_dim_),
                              gaussian_plugin::Mlp::parse_hidden(params.real_list("hidden"), "mlp"), 1,
                              gaussian_plugin::Activation::tanh);
  const auto p = static_cast<Eigen::Index>(net_.parameter_count());
  theta_.setZero(p);
  m_.setZero(p);
  v_.setZero(p);
  gradient_.setZero(p);
  input_moments_ = RunningMoments(obs_dim_, prior_count);
  target_moments_ = RunningMoments(1, prior_count);
  moments_partial_.resize(moments_size());
  chunk_inputs_.resize(input_dim_, predict_chunk);
  outputs_.resize(1, predict_chunk);
}

void MlpValueFunction::initialize(Rng& rng) {
  // normc (baselines' U.normc_initializer(1.0)): each unit's incoming weights are a
  // standard normal vector scaled to norm 1; biases 0.
  theta_.setZero();
  const auto& sizes = net_.sizes();
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    const auto n_in = static_cast<Eigen::Index>(sizes[l]), n_out = static_cast<Eigen::Index>(sizes[l + 1]);
    Eigen::Map<Eigen::MatrixXd> w(theta_.data() + net_.weight_offset(l), n_out, n_in);
    for (Eigen::Index i = 0; i < n_out; ++i) {
      for (Eigen::Index k = 0; k < n_in; ++k) w(i, k) = rng.normal();
      w.row(i) /= w.row(i).norm();
    }
  }
}

double MlpValueFunction::target_std() const {
  return normalize_targets_ ? std::sqrt(std::max(target_moments_.variance()(0), target_variance_floor)) : 1.0;
}

void MlpValueFunction::update_target_moments(double count, double batch_mean, double batch_variance) {
  const double old_mean = target_moments_.mean()(0), old_std = target_std();
  target_moments_.add(count, Eigen::VectorXd::Constant(1, batch_mean),
                      Eigen::VectorXd::Constant(1, batch_variance));
  if (!fitted_) return;  // nothing learnt yet to preserve
  const double new_mean = target_moments_.mean()(0), new_std = target_std();
  // The output unit y = w . h + b predicts mean + std y; keep that value for every h.
  const std::size_t last = net_.layers() - 1;
  const auto width = static_cast<Eigen::Index>(net_.sizes()[last]);
  double* w = theta_.data() + net_.weight_offset(last);
  for (Eigen::Index k = 0; k < width; ++k) w[k] *= old_std / new_std;
  w[width] = (old_std * w[width] + old_mean - new_mean) / new_std;
}

void MlpValueFunction::network_inputs(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                      const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                                      Eigen::Ref<Eigen::MatrixXd> inputs) const {
  const Eigen::VectorXd& mean = input_moments_.mean();
  const Eigen::VectorXd& variance = input_moments_.variance();
  for (Eigen::Index k = 0; k < observations.cols(); ++k) {
    for (Eigen::Index i = 0; i < obs_dim_; ++i) {
      double x = observations(i, k);
      if (normalize_observations_)
        x = std::clamp((x - mean(i)) / std::sqrt(std::max(variance(i), input_variance_floor)),
                       -observation_clip_, observation_clip_);
      inputs(i, k) = x;
    }
    if (time_input_) inputs(obs_dim_, k) = time_steps(k) / time_scale_;
  }
}

double MlpValueFunction::add_squared_error(const double* weights,
                                           const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                           const Eigen::Ref<const Eigen::VectorXd>& z, double* gradient) {
  // Eigen's matrix products, vectorised over a layer's units: a block's share of a
  // minibatch is often one or two columns, which the column-lane kernel of predict()
  // (gaussian_plugin::Mlp) would run at a fraction of its width. Every buffer is this
  // critic's own, so a call's bits depend on its inputs only (Eigen's rounding can depend
  // on a buffer's alignment); `gradient` is only added to.
  const Eigen::Index n = inputs.cols();
  const std::size_t layers = net_.layers();
  const auto& sizes = net_.sizes();
  if (activations_.size() != layers) activations_.resize(layers);
  for (std::size_t l = 0; l < layers; ++l) {
    Eigen::MatrixXd& a = activations_[l];
    const auto rows = static_cast<Eigen::Index>(sizes[l + 1]);
    if (a.rows() != rows || a.cols() < n) a.resize(rows, n);
  }
  const auto weight = [&](std::size_t l) {
    return Eigen::Map<const Eigen::MatrixXd>(weights + net_.weight_offset(l),
                                             static_cast<Eigen::Index>(sizes[l + 1]),
                                             static_cast<Eigen::Index>(sizes[l]));
  };
  const auto bias = [&](std::size_t l) {
    return Eigen::Map<const Eigen::VectorXd>(weights + net_.weight_offset(l) + sizes[l + 1] * sizes[l],
                                             static_cast<Eigen::Index>(sizes[l + 1]));
  };
  // A few columns go one matrix-vector product each: a matrix product would pack the whole
  // weight matrix for them, which costs as much as the product.
  const auto multiply = [n](const auto& w, const auto& x, auto&& y) {
    if (n >= product_columns)
      y.noalias() = w * x;
    else
      for (Eigen::Index k = 0; k < n; ++k) y.col(k).noalias() = w * x.col(k);
  };
  for (std::size_t l = 0; l < layers; ++l) {
    auto a = activations_[l].leftCols(n);
    if (l == 0)
      multiply(weight(l), inputs, a);
    else
      multiply(weight(l), activations_[l - 1].leftCols(n), a);
    a.colwise() += bias(l);
    if (l + 1 < layers) apply_tanh(a.data(), a.size());
  }
  const auto p = static_cast<Eigen::Index>(net_.parameter_count());
  if (block_gradient_.size() != p) block_gradient_.resize(p);
  // Each layer's weights and biases are assigned once below: no zeroing needed.
  if (delta_.cols() < n) {
    const auto widest = static_cast<Eigen::Index>(*std::max_element(sizes.begin(), sizes.end()));
    delta_.resize(widest, n);
    delta_below_.resize(widest, n);
  }
  double sum = 0.0;
  auto top = activations_[layers - 1].leftCols(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double r = top(0, k) - z(k);
    sum += r * r;
    delta_(0, k) = 2.0 * r;
  }
  for (std::size_t l = layers; l-- > 0;) {
    const auto rows = static_cast<Eigen::Index>(sizes[l + 1]), cols = static_cast<Eigen::Index>(sizes[l]);
    const auto delta = delta_.topLeftCorner(rows, n);
    Eigen::Map<Eigen::MatrixXd> gw(block_gradient_.data() + net_.weight_offset(l), rows, cols);
    Eigen::Map<Eigen::VectorXd> gb(block_gradient_.data() + net_.weight_offset(l) + rows * cols, rows);
    if (l == 0)
      gw.noalias() = delta * inputs.transpose();
    else
      gw.noalias() = delta * activations_[l - 1].leftCols(n).transpose();
    gb = delta.rowwise().sum();
    if (l == 0) break;
    // delta below = W^T delta times tanh' = 1 - a^2 at the layer below's activations.
    auto below = delta_below_.topLeftCorner(cols, n);
    multiply(weight(l).transpose(), delta, below);
    below.array() *= 1.0 - activations_[l - 1].leftCols(n).array().square();
    delta_.topLeftCorner(cols, n) = below;
  }
  Eigen::Map<Eigen::VectorXd>(gradient, p) += block_gradient_;
  return sum;
}

double MlpValueFunction::loss(const Eigen::Ref<const Eigen::VectorXd>& weights,
                              const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                              const Eigen::Ref<const Eigen::VectorXd>& z,
                              Eigen::Ref<Eigen::VectorXd> gradient) {
  const Eigen::Index n = inputs.cols();
  const auto p = static_cast<Eigen::Index>(net_.parameter_count());
  if (weights.size() != p || gradient.size() != p || inputs.rows() != input_dim_ || z.size() != n || n == 0)
    throw std::invalid_argument("mlp: loss() expects " + std::to_string(p) +
                                " weights and gradient entries and " + std::to_string(input_dim_) +
                                " x n inputs with n > 0 targets");
  gradient.setZero();
  const double sum = add_squared_error(weights.data(), inputs, z, gradient.data());
  gradient /= static_cast<double>(n);
  return sum / static_cast<double>(n);
}

void MlpValueFunction::adam_step() {
  // baselines' MpiAdam: the bias corrections folded into the step size.
  adam_steps_ += 1.0;
  m_ = beta1 * m_ + (1.0 - beta1) * gradient_;
  v_ = beta2 * v_ + (1.0 - beta2) * gradient_.cwiseAbs2();
  const double step =
      learning_rate_ * std::sqrt(1.0 - std::pow(beta2, adam_steps_)) / (1.0 - std::pow(beta1, adam_steps_));
  theta_.array() -= step * m_.array() / (v_.array().sqrt() + adam_epsilon_);
}

void MlpValueFunction::begin_fit(Eigen::Index columns_total, Rng& rng) {
  check_fit_size("mlp", columns_total);
  rng_ = &rng;
  columns_ = columns_total;
  if (!fitted_) initialize(rng);
  // floor(T / minibatch) full minibatches, or one of all T samples when T < minibatch.
  minibatch_size_ = std::min<Eigen::Index>(minibatch_, columns_total);
  minibatches_ = columns_total / minibatch_size_;
  epoch_ = 0;
  next_minibatch_ = 0;
  in_round_ = false;
  if (normalize_observations_ || normalize_targets_) {
    stage_ = Stage::means;
  } else {
    fitted_ = true;
    stage_ = Stage::minibatches;
  }
}

bool MlpValueFunction::next_round(FitRound& round) {
  if (stage_ == Stage::idle || in_round_)
    throw std::logic_error("mlp: next_round() outside a fit or before the round's finish_round()");
  if (stage_ == Stage::means || stage_ == Stage::squares) {
    round.over_all_columns(moments_size());
  } else {
    if (epoch_ == epochs_) {
      stage_ = Stage::idle;
      rng_ = nullptr;
      return false;
    }
    if (next_minibatch_ == 0) {  // a fresh permutation per epoch (Fisher-Yates)
      order_.resize(static_cast<std::size_t>(columns_));
      std::iota(order_.begin(), order_.end(), Eigen::Index{0});
      for (Eigen::Index i = columns_ - 1; i > 0; --i) {
        const auto j = std::min(i, static_cast<Eigen::Index>(rng_->uniform() * static_cast<double>(i + 1)));
        std::swap(order_[static_cast<std::size_t>(i)], order_[static_cast<std::size_t>(j)]);
      }
    }
    round.over_listed_columns(theta_.size());
    const auto first = order_.begin() + next_minibatch_ * minibatch_size_;
    round.columns.insert(round.columns.end(), first, first + minibatch_size_);
  }
  in_round_ = true;
  return true;
}

void MlpValueFunction::add_partial(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                   const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                                   const Eigen::Ref<const Eigen::VectorXd>& targets,
                                   Eigen::Ref<Eigen::VectorXd> out) {
  if (!in_round_) throw std::logic_error("mlp: add_partial() outside a round");
  const Eigen::Index n = observations.cols();
  switch (stage_) {
    // The moments are summed into this critic's own vector, then added to `out` entry by
    // entry: Eigen vectorises a row sum from the destination's first aligned entry (packets
    // add in a tree, the other entries in order), and the host's `out` lies wherever the
    // heap put it (16-byte aligned), so summing into it would round by its address.
    case Stage::means:
      check_partial_inputs("mlp", obs_dim_, observations, time_steps, targets, out, moments_size());
      moments_partial_.head(obs_dim_).noalias() = observations.rowwise().sum();
      moments_partial_(obs_dim_) = targets.sum();
      out += moments_partial_;
      return;
    case Stage::squares:
      check_partial_inputs("mlp", obs_dim_, observations, time_steps, targets, out, moments_size());
      moments_partial_.head(obs_dim_).noalias() =
          (observations.colwise() - batch_mean_.head(obs_dim_)).array().square().rowwise().sum().matrix();
      moments_partial_(obs_dim_) = (targets.array() - batch_mean_(obs_dim_)).square().sum();
      out += moments_partial_;
      return;
    case Stage::minibatches: {
      check_partial_inputs("mlp", obs_dim_, observations, time_steps, targets, out, theta_.size());
      if (block_inputs_.cols() < n) {
        block_inputs_.resize(input_dim_, n);
        block_z_.resize(n);
      }
      network_inputs(observations, time_steps, block_inputs_.leftCols(n));
      const double mean = normalize_targets_ ? target_moments_.mean()(0) : 0.0, std = target_std();
      block_z_.head(n) = (targets.array() - mean) / std;
      add_squared_error(theta_.data(), block_inputs_.leftCols(n), block_z_.head(n), out.data());
      return;
    }
    case Stage::idle:
      break;
  }
  throw std::logic_error("mlp: add_partial() outside a fit");
}

void MlpValueFunction::finish_round(const Eigen::Ref<const Eigen::VectorXd>& sum) {
  if (!in_round_) throw std::logic_error("mlp: finish_round() outside a round");
  in_round_ = false;
  const Stage stage = stage_;
  stage_ = Stage::idle;  // an error below ends the fit
  const auto t = static_cast<double>(columns_);
  if (stage == Stage::means || stage == Stage::squares) {
    check_sum_size("mlp", sum, moments_size());
    if (!sum.allFinite())
      throw std::runtime_error(std::string("mlp: the batch's ") +
                               (stage == Stage::means ? "sums" : "squared deviations") +
                               " of observations and targets are not finite (values too large)");
    if (stage == Stage::means) {
      batch_mean_ = sum / t;
      stage_ = Stage::squares;
      return;
    }
    if (normalize_observations_) input_moments_.add(t, batch_mean_.head(obs_dim_), sum.head(obs_dim_) / t);
    if (normalize_targets_) update_target_moments(t, batch_mean_(obs_dim_), sum(obs_dim_) / t);
    fitted_ = true;
    stage_ = Stage::minibatches;
    return;
  }
  check_sum_size("mlp", sum, theta_.size());
  if (!sum.allFinite())
    throw std::runtime_error("mlp: the squared error's gradient over minibatch " +
                             std::to_string(next_minibatch_) + " of epoch " + std::to_string(epoch_) +
                             " is not finite; the weights are left as before this step");
  gradient_ = sum / static_cast<double>(minibatch_size_);
  adam_step();
  if (++next_minibatch_ == minibatches_) {
    next_minibatch_ = 0;
    ++epoch_;
  }
  stage_ = Stage::minibatches;
}

void MlpValueFunction::predict(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                               const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                               Eigen::Ref<Eigen::VectorXd> values) {
  check_predict_inputs("mlp", obs_dim_, observations, time_steps, values);
  if (!fitted_) {
    values.setZero();
    return;
  }
  const double mean = normalize_targets_ ? target_moments_.mean()(0) : 0.0, std = target_std();
  for (Eigen::Index c0 = 0; c0 < observations.cols(); c0 += predict_chunk) {
    const Eigen::Index w = std::min(predict_chunk, observations.cols() - c0);
    network_inputs(observations.middleCols(c0, w), time_steps.segment(c0, w), chunk_inputs_.leftCols(w));
    auto out = outputs_.leftCols(w);
    net_.forward(theta_.data(), chunk_inputs_.leftCols(w), out);
    for (Eigen::Index k = 0; k < w; ++k) values(c0 + k) = mean + std * out(0, k);
  }
}

Eigen::VectorXd MlpValueFunction::state() const {
  const Eigen::Index p = theta_.size();
  Eigen::VectorXd s(2 + 3 * p + input_moments_.state_size() + target_moments_.state_size());
  s(0) = fitted_ ? 1.0 : 0.0;
  s(1) = adam_steps_;
  s.segment(2, p) = theta_;
  s.segment(2 + p, p) = m_;
  s.segment(2 + 2 * p, p) = v_;
  input_moments_.write(s.data() + 2 + 3 * p);
  target_moments_.write(s.data() + 2 + 3 * p + input_moments_.state_size());
  return s;
}

void MlpValueFunction::restore(const Eigen::Ref<const Eigen::VectorXd>& state) {
  const Eigen::Index p = theta_.size();
  check_state_size("mlp", state, 2 + 3 * p + input_moments_.state_size() + target_moments_.state_size());
  if (state(0) != 0.0 && state(0) != 1.0)
    throw std::invalid_argument("mlp: restore() got a state whose first number (fitted) is neither 0 nor 1");
  fitted_ = state(0) == 1.0;
  adam_steps_ = state(1);
  theta_ = state.segment(2, p);
  m_ = state.segment(2 + p, p);
  v_ = state.segment(2 + 2 * p, p);
  input_moments_.read(state.data() + 2 + 3 * p);
  target_moments_.read(state.data() + 2 + 3 * p + input_moments_.state_size());
}

}  // namespace pois::critics_plugin
