#include "a_pois.hpp"

#include <cmath>
#include <limits>
#include <pois/gaussian.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "pois/algorithms/importance_sampling.hpp"
#include "pois/algorithms/log_sum_exp.hpp"
#include "pois/algorithms/slots.hpp"

namespace pois {

const SettingsSchema<PoisSettings>& APois::settings_schema() {
  static const SettingsSchema<PoisSettings> schema = pois_settings_schema(a_pois_defaults(), true);
  return schema;
}

AlgorithmSpec APois::spec() {
  AlgorithmSpec a;
  a.behaviour = Behaviour::action_based;
  a.settings = settings_schema().params();
  a.slots = {slots::gaussian_policy(), slots::divergence("renyi", "exact divergence of the policy's family"),
             slots::step({Kind::step_rule, Kind::optimizer}, "parabolic", "offline step rule or optimizer")};
  return a;
}

namespace {
const PoisSettings& checked(const PoisSettings& s, const AlgorithmComponents& c) {
  check_pois_setup("a-pois", APois::spec(), s, c);
  return s;
}
}  // namespace

APoisSurrogate::APoisSurrogate(ActionPolicy& policy, Divergence& divergence, const PoisSettings& settings,
                               ParallelPolicy::Factory make_policy, WorkerPool* pool)
    : policy_(policy, std::move(make_policy), pool), divergence_(divergence), settings_(settings) {}

std::size_t APoisSurrogate::dimension() const {
  return policy_.primary().parameter_count();
}

void APoisSurrogate::prepare(const Eigen::VectorXd& theta, const Batch& batch) {
  const Eigen::Index n = static_cast<Eigen::Index>(batch.episodes());
  const Eigen::Index t = static_cast<Eigen::Index>(batch.timesteps());
  if (batch.returns.size() != n || batch.observations.cols() != t || batch.actions.cols() != t)
    throw std::invalid_argument("a-pois: batch returns, observations and actions disagree with its offsets");
  batch_ = &batch;
  action_dim_ = batch.actions.rows();
  values_ = batch.returns;
  if (settings_.center_returns && n > 0) values_.array() -= values_.mean();
  bound_ = Bound::make(settings_.bound, settings_.delta, values_);
  natural_fallbacks_ = 0;

  // resize() keeps the allocation when the shape is unchanged (same N and T as before).
  const Eigen::Index rows = 2 * action_dim_;
  behavioural_dist_.resize(rows, t);
  target_dist_.resize(rows, t);
  divergence_gradient_.resize(rows, t);
  upstream_.resize(rows, t);
  step_divergence_.resize(t);
  log_behavioural_.resize(t);
  log_weights_.resize(n);
  coefficients_.resize(n);
  total_coefficients_.resize(n);
  episode_divergence_.resize(n);
  divergence_share_.resize(n);
  normalized_.resize(n);
  cg_tmp_.resize(n);

  first_ = batch.local_first;
  last_ = batch.local_end();
  first_column_ = static_cast<Eigen::Index>(batch.offsets[first_]);
  columns_ = static_cast<Eigen::Index>(batch.offsets[last_]) - first_column_;
  local_offsets_.assign(batch.offsets.begin() + static_cast<std::ptrdiff_t>(first_),
                        batch.offsets.begin() + static_cast<std::ptrdiff_t>(last_) + 1);
  policy_.reserve(t);
  policy_.set_layout(batch, communicator_);
  policy_.forward(theta, batch.observations, behavioural_dist_);
  for (Eigen::Index k = first_column_; k < first_column_ + columns_; ++k)
    log_behavioural_(k) =
        gaussian::log_density(behavioural_dist_.col(k).data(), batch.actions.col(k).data(), action_dim_);
}

void APoisSurrogate::gather_episodes(const Eigen::MatrixXd& local, Eigen::MatrixXd& all) {
  const Eigen::Index rows = local.rows(), n = static_cast<Eigen::Index>(batch_->episodes());
  if (!communicator_) {
    all = local;
    return;
  }
  send_.assign(local.data(), local.data() + local.size());
  communicator_->all_gather(send_, receive_, counts_);
  if (static_cast<Eigen::Index>(receive_.size()) != rows * n)
    throw std::runtime_error("a-pois: the ranks' episodes do not add up to the batch");
  all = Eigen::Map<const Eigen::MatrixXd>(receive_.data(), rows, n);
}

void APoisSurrogate::log_weights_at(const Eigen::VectorXd& x, const Derivatives* divergence) {
  const Batch& b = *batch_;
  policy_.forward(x, b.observations, target_dist_);
  // Two rows always (the second unused without `divergence`): one shape, no reallocation.
  local_values_.resize(2, static_cast<Eigen::Index>(last_ - first_));
  if (!divergence) local_values_.row(1).setZero();
  for (std::size_t i = first_; i < last_; ++i) {
    double l = 0.0;
    for (std::size_t k = b.offsets[i]; k < b.offsets[i + 1]; ++k) {
      const auto c = static_cast<Eigen::Index>(k);
      l += gaussian::log_density(target_dist_.col(c).data(), b.actions.col(c).data(), action_dim_) -
           log_behavioural_(c);
    }
    local_values_(0, static_cast<Eigen::Index>(i - first_)) = l;
  }
  if (divergence) {
    // This rank's steps only (all of them in one process).
    const Eigen::Index c0 = first_column_, len = columns_;
    if (*divergence != Derivatives::value_only)
      divergence_.evaluate_with_gradient(
          target_dist_.middleCols(c0, len), behavioural_dist_.middleCols(c0, len),
          step_divergence_.segment(c0, len), divergence_gradient_.middleCols(c0, len));
    else
      divergence_.evaluate(target_dist_.middleCols(c0, len), behavioural_dist_.middleCols(c0, len),
                           step_divergence_.segment(c0, len));
    for (std::size_t i = first_; i < last_; ++i) {
      const auto lo = static_cast<Eigen::Index>(b.offsets[i]);
      const auto hi = static_cast<Eigen::Index>(b.offsets[i + 1]);
      local_values_(1, static_cast<Eigen::Index>(i - first_)) = step_divergence_.segment(lo, hi - lo).sum();
    }
  }
  gather_episodes(local_values_, gathered_);
  log_weights_ = gathered_.row(0).transpose();
  if (divergence) episode_divergence_ = gathered_.row(1).transpose();
}

bool APoisSurrogate::compute(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) {
  const Batch& b = *batch_;
  const Eigen::Index n = log_weights_.size();
  log_weights_at(x, &what);
  out.estimate = estimators::estimate(settings_.estimator, log_weights_, values_, coefficients_);

  const bool gradients = what != Derivatives::value_only;
  // log d2hat = LSE_i(sum_t D_t) - log N; d d2hat / d D_t = d2hat * share_i.
  const double lse = estimators::normalized_weights(episode_divergence_, divergence_share_);
  const double d2 = std::exp(lse - std::log(static_cast<double>(n)));
  out.divergence = d2;

  last_ess_ = std::numeric_limits<double>::quiet_NaN();
  if (bound_.uses_ess() || diagnostics_) last_ess_ = estimators::effective_sample_size(log_weights_);
  out.value = bound_.value(out.estimate, d2, last_ess_);
  if (!gradients) return true;

  total_coefficients_ = coefficients_;
  if (bound_.uses_ess())
    estimators::effective_sample_size(log_weights_, bound_.ess_derivative(last_ess_), total_coefficients_);
  const bool d2_finite = std::isfinite(d2);
  const double d2_scale = bound_.uses_d2() && d2_finite ? bound_.d2_derivative(d2) * d2 : 0.0;

  // Upstream per state: c_i d log pi / d dist_t + dL/dd2 d2hat share_i dD_t/d dist_t.
  // `c` null: no estimate part; divergence_scale 0: no divergence part.
  const auto fill_upstream = [&](const Eigen::VectorXd* c, double divergence_scale) {
    upstream_.middleCols(first_column_, columns_).setZero();
    for (auto i = static_cast<Eigen::Index>(first_); i < static_cast<Eigen::Index>(last_); ++i) {
      const double ci = c ? (*c)(i) : 0.0;
      const double di = divergence_scale != 0.0 ? divergence_scale * divergence_share_(i) : 0.0;
      for (std::size_t k = b.offsets[static_cast<std::size_t>(i)];
           k < b.offsets[static_cast<std::size_t>(i) + 1]; ++k) {
        const auto t = static_cast<Eigen::Index>(k);
        if (ci != 0.0)
          gaussian::add_log_density_gradient(target_dist_.col(t).data(), b.actions.col(t).data(), action_dim_,
                                             ci, upstream_.col(t).data());
        if (di != 0.0) upstream_.col(t) += di * divergence_gradient_.col(t);
      }
    }
  };
  const Eigen::Index p = x.size();
  fill_upstream(&total_coefficients_, d2_scale);
  out.gradient.setZero(p);
  policy_.backward(x, b.observations, upstream_, out.gradient);
  if (what == Derivatives::value_gradient_and_parts) {
    fill_upstream(&coefficients_, 0.0);
    out.estimate_gradient.setZero(p);
    policy_.backward(x, b.observations, upstream_, out.estimate_gradient);
    // An infinite d2hat has no gradient: NaN marks the point as failed.
    fill_upstream(nullptr, d2_finite ? d2 : std::numeric_limits<double>::quiet_NaN());
    out.divergence_gradient.setZero(p);
    policy_.backward(x, b.observations, upstream_, out.divergence_gradient);
  }
  return true;
}

void APoisSurrogate::fisher_product(const Eigen::VectorXd& v, Eigen::VectorXd& out) {
  // F v = sum_i wtilde_i g_i (g_i^T v) + damping v, without forming F.
  cg_tmp_.noalias() = scores_.transpose() * v;
  cg_tmp_.array() *= normalized_.array();
  out.noalias() = scores_ * cg_tmp_;
  out += settings_.fisher_damping * v;
}

void APoisSurrogate::direction(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& out) {
  out.resize(g.size());
  if (!settings_.natural_gradient) {
    out = g;
    return;
  }
  const Batch& b = *batch_;
  const Eigen::Index p = g.size();
  log_weights_at(x);
  estimators::normalized_weights(log_weights_, normalized_);
  upstream_.middleCols(first_column_, columns_).setZero();
  for (Eigen::Index t = first_column_; t < first_column_ + columns_; ++t)
    gaussian::add_log_density_gradient(target_dist_.col(t).data(), b.actions.col(t).data(), action_dim_, 1.0,
                                       upstream_.col(t).data());
  // Per-episode score vectors of this rank's episodes; every rank then has all N of them
  // (P x N numbers, not steps) and solves the same system.
  local_scores_.setZero(p, static_cast<Eigen::Index>(last_ - first_));
  policy_.backward_segments(x, b.observations, upstream_, local_offsets_, local_scores_);
  gather_episodes(local_scores_, scores_);
  // Conjugate gradient on F n = g from n = 0.
  out.setZero();
  cg_r_ = g;
  cg_p_ = g;
  double rs = cg_r_.squaredNorm();
  for (int k = 0; k < settings_.cg_iterations && rs > 1e-300; ++k) {
    fisher_product(cg_p_, cg_q_);
    const double pq = cg_p_.dot(cg_q_);
    if (!(pq > 0.0)) break;
    const double alpha = rs / pq;
    out += alpha * cg_p_;
    cg_r_ -= alpha * cg_q_;
    const double rs_new = cg_r_.squaredNorm();
    if (std::sqrt(rs_new) < 1e-12 * std::sqrt(g.squaredNorm())) break;
    cg_p_ = cg_r_ + (rs_new / rs) * cg_p_;
    rs = rs_new;
  }
  const double gn = g.dot(out);
  if (!(gn > 0.0) || !std::isfinite(gn) || !out.allFinite()) {
    out = g;
    ++natural_fallbacks_;
  }
}

APois::APois(const Params& settings, const AlgorithmComponents& components)
    : APois(settings_schema().read(settings), components) {}

APois::APois(const PoisSettings& settings, const AlgorithmComponents& components)
    : settings_(checked(settings, components)),
      components_(components),
      surrogate_(*components.policy, *components.divergence, settings_, components.make_policy,
                 components.pool) {
  set_parameters(components.initial_parameters);
}

void APois::set_parameters(const Eigen::VectorXd& x) {
  if (x.size() != static_cast<Eigen::Index>(components_.policy->parameter_count()))
    throw std::invalid_argument("a-pois: theta has " + std::to_string(x.size()) + " entries, the policy " +
                                std::to_string(components_.policy->parameter_count()));
  theta_ = x;
}

bool APois::distribute(Communicator* communicator) {
  surrogate_.set_communicator(communicator);
  return true;
}

IterationReport APois::update(const Batch& batch) {
  IterationReport report;
  if (batch.episodes() == 0) {
    report.events.push_back("empty batch; parameters unchanged");
    return report;
  }
  surrogate_.prepare(theta_, batch);
  const PhaseLimits limits{settings_.max_offline_iterations, settings_.gradient_tolerance,
                           settings_.improvement_tolerance};
  theta_ =
      run_offline_phase(surrogate_, components_.step_rule, components_.optimizer, theta_, limits, report);
  if (surrogate_.natural_fallbacks() > 0)
    report.events.push_back("estimated natural gradient fell back to the plain gradient " +
                            std::to_string(surrogate_.natural_fallbacks()) + " time(s)");
  return report;
}

}  // namespace pois
