#include "mlp_value_function.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "value_function_checks.hpp"

namespace pois::critics_plugin {

namespace {

constexpr double beta1 = 0.9, beta2 = 0.999;   // Adam's (Kingma and Ba) and baselines' defaults
constexpr double prior_count = 1e-2;           // baselines' RunningMeanStd epsilon
constexpr double input_variance_floor = 1e-2;  // ppo1: std = sqrt(max(var, 1e-2))
constexpr double target_variance_floor = 1e-8;

}  // namespace

ParamSchema MlpValueFunction::schema() {
  return ParamSchema()
      .real_list("hidden", {64.0, 64.0}, "tanh hidden layer sizes (OpenAI baselines ppo1 run_mujoco: 64, 64)")
      .at_least(1.0)
      .real("learning_rate", 3e-4, "Adam step size (ppo1 run_mujoco optim_stepsize 3e-4)")
      .greater_than(0.0)
      .integer("epochs", 10, "passes over the batch per fit (ppo1 run_mujoco optim_epochs 10)")
      .at_least(1)
      .integer("minibatch", 64, "samples per Adam step (ppo1 run_mujoco optim_batchsize 64)")
      .at_least(1)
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
  const auto batch = static_cast<Eigen::Index>(minibatch_);
  batch_inputs_.resize(input_dim_, batch);
  batch_z_.resize(batch);
  chunk_inputs_.resize(input_dim_, predict_chunk);
  outputs_.resize(1, std::max(predict_chunk, batch));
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

void MlpValueFunction::update_target_moments(const Eigen::Ref<const Eigen::VectorXd>& targets) {
  const double old_mean = target_moments_.mean()(0), old_std = target_std();
  target_moments_.add(Eigen::Map<const Eigen::MatrixXd>(targets.data(), 1, targets.size()));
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

double MlpValueFunction::loss(const Eigen::Ref<const Eigen::VectorXd>& weights,
                              const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                              const Eigen::Ref<const Eigen::VectorXd>& z,
                              Eigen::Ref<Eigen::VectorXd> gradient) {
  const Eigen::Index n = inputs.cols();
  if (outputs_.cols() < n) outputs_.resize(1, n);
  auto out = outputs_.leftCols(n);
  net_.forward(weights.data(), inputs, out);
  double sum = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double r = out(0, k) - z(k);
    sum += r * r;
    out(0, k) = 2.0 * r / static_cast<double>(n);  // becomes the upstream gradient
  }
  gradient.setZero();
  net_.backward(weights.data(), inputs, out, gradient.data());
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

void MlpValueFunction::fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                           const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                           const Eigen::Ref<const Eigen::VectorXd>& targets, Rng& rng) {
  check_fit_inputs("mlp", obs_dim_, observations, time_steps, targets);
  const Eigen::Index t = observations.cols();
  if (!fitted_) initialize(rng);
  if (normalize_observations_) input_moments_.add(observations);
  if (normalize_targets_) update_target_moments(targets);
  fitted_ = true;

  if (inputs_.cols() < t) {
    inputs_.resize(input_dim_, t);
    z_.resize(t);
  }
  network_inputs(observations, time_steps, inputs_.leftCols(t));
  const double mean = normalize_targets_ ? target_moments_.mean()(0) : 0.0, std = target_std();
  z_.head(t) = (targets.array() - mean) / std;

  const Eigen::Index size = std::min<Eigen::Index>(minibatch_, t),
                     batches = std::max<Eigen::Index>(1, t / size);
  order_.resize(static_cast<std::size_t>(t));
  for (std::int64_t epoch = 0; epoch < epochs_; ++epoch) {
    std::iota(order_.begin(), order_.end(), Eigen::Index{0});
    for (Eigen::Index i = t - 1; i > 0; --i) {  // Fisher-Yates
      const auto j = std::min(i, static_cast<Eigen::Index>(rng.uniform() * static_cast<double>(i + 1)));
      std::swap(order_[static_cast<std::size_t>(i)], order_[static_cast<std::size_t>(j)]);
    }
    for (Eigen::Index b = 0; b < batches; ++b) {
      for (Eigen::Index c = 0; c < size; ++c) {
        const Eigen::Index k = order_[static_cast<std::size_t>(b * size + c)];
        batch_inputs_.col(c) = inputs_.col(k);
        batch_z_(c) = z_(k);
      }
      loss(theta_, batch_inputs_.leftCols(size), batch_z_.head(size), gradient_);
      adam_step();
    }
  }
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
