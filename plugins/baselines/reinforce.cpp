#include "reinforce.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <pois/gaussian.hpp>
#include <stdexcept>
#include <string>

#include "pois/algorithms/advantages.hpp"
#include "pois/algorithms/gradient_step.hpp"
#include "pois/algorithms/packed_state.hpp"
#include "pois/algorithms/random_streams.hpp"
#include "pois/algorithms/slots.hpp"
#include "pois/algorithms/validate_components.hpp"
#include "pois/algorithms/value_fit.hpp"

namespace pois {

const SettingsSchema<ReinforceSettings>& Reinforce::settings_schema() {
  using S = ReinforceSettings;
  static const SettingsSchema<S> schema =
      SettingsSchema<S>()
          .choice(
              "estimator", &S::estimator,
              {{"gpomdp", GradientEstimator::gpomdp}, {"reinforce", GradientEstimator::reinforce}},
              "G(PO)MDP (each reward weighted by the scores before it) or REINFORCE (by the whole episode's)")
          .choice("baseline", &S::baseline,
                  {{"optimal", BaselineKind::optimal},
                   {"mean", BaselineKind::mean},
                   {"none", BaselineKind::none},
                   {"value", BaselineKind::value}},
                  "per-component variance-minimising baseline, the batch mean, none, or the [value_function] "
                  "critic");
  return schema;
}

AlgorithmSpec Reinforce::spec() {
  AlgorithmSpec a;
  a.behaviour = Behaviour::action_based;
  a.settings = settings_schema().params();
  a.slots = {
      slots::gaussian_policy(),
      slots::step({Kind::step_rule}, "adam", "step rule along the gradient, once per batch"),
      slots::critic("linear-feature", "critic V(s, t) for baseline = \"value\" (unused otherwise)", true)};
  return a;
}

PolicyGradientEstimator::PolicyGradientEstimator(ActionPolicy& policy, const ReinforceSettings& settings,
                                                 double gamma, ParallelPolicy::Factory make_policy,
                                                 WorkerPool* pool)
    : settings_(settings), gamma_(gamma), policy_(policy, std::move(make_policy), pool), pool_(pool) {}

void PolicyGradientEstimator::sum_blocks(const Batch& b, Eigen::Index length, const BlockPartial& partial,
                                         Eigen::VectorXd& acc) {
  const std::size_t n = b.episodes(), blocks = layout_.last_block - layout_.first_block;
  // One buffer for every round, grown only: no fresh pages to fault in each iteration.
  const std::size_t size = static_cast<std::size_t>(length) * blocks;
  if (partials_.size() < size) partials_.resize(size);
  std::fill_n(partials_.begin(), size, 0.0);
  Eigen::Map<Eigen::MatrixXd> partials(partials_.data(), length, static_cast<Eigen::Index>(blocks));
  const auto block = [&](std::size_t k, std::size_t /*worker*/) {
    const std::size_t index = layout_.first_block + k;
    partial(block_start(n, index), block_start(n, index + 1), partials.col(static_cast<Eigen::Index>(k)));
  };
  if (pool_ && pool_->size() > 1 && blocks > 1)
    pool_->for_each(blocks, block);
  else
    for (std::size_t k = 0; k < blocks; ++k) block(k, 0);
  acc.setZero(length);
  if (communicator_)
    communicator_->ordered_sum(partials_.data(), static_cast<std::size_t>(length), blocks, acc.data());
  else
    for (std::size_t k = 0; k < blocks; ++k) acc += partials.col(static_cast<Eigen::Index>(k));
}

void PolicyGradientEstimator::upstream(const Batch& b, bool weighted) {
  const Eigen::Index a = b.actions.rows();
  upstream_.resize(2 * a, static_cast<Eigen::Index>(b.timesteps()));
  for (Eigen::Index c = first_column_; c < end_column_; ++c) {
    upstream_.col(c).setZero();
    gaussian::add_log_density_gradient(distribution_.col(c).data(), b.actions.col(c).data(), a,
                                       weighted ? weights_(c) : 1.0, upstream_.col(c).data());
  }
}

void PolicyGradientEstimator::estimate(const Eigen::VectorXd& theta, const Batch& b,
                                       const Eigen::VectorXd* values, Eigen::VectorXd& g) {
  const std::size_t n = b.episodes();
  g.setZero(theta.size());
  if (n == 0) return;
  layout_ =
      communicator_ ? batch_layout(n, communicator_->rank(), communicator_->size()) : batch_layout(n, 0, 1);
  if (b.local_first != layout_.first_episode || b.local_end() != layout_.last_episode)
    throw std::logic_error("policy gradient: the batch's local episodes are not this rank's blocks");
  first_column_ = static_cast<Eigen::Index>(b.offsets[layout_.first_episode]);
  end_column_ = static_cast<Eigen::Index>(b.offsets[layout_.last_episode]);
  longest_ = 0;
  for (std::size_t i = 0; i < n; ++i) longest_ = std::max(longest_, b.length(i));
  // pi_theta at this rank's columns, chunked within its blocks.
  policy_.set_layout(b, communicator_);
  distribution_.resize(2 * b.actions.rows(), static_cast<Eigen::Index>(b.timesteps()));
  policy_.forward(theta, b.observations, distribution_);
  if (settings_.baseline != BaselineKind::optimal)
    weighted_steps(theta, b, values, g);
  else if (settings_.estimator == GradientEstimator::reinforce)
    reinforce_optimal(theta, b, g);
  else
    gpomdp_optimal(theta, b, g);
  g *= 1.0 / static_cast<double>(n);
}

template <class Terms>
void PolicyGradientEstimator::leave_one_out_sums(const Batch& b, Eigen::Index cells, const Terms& terms) {
  cells_ = cells;
  sum_blocks(
      b, 2 * cells,
      [&](std::size_t first, std::size_t end, Eigen::Ref<Eigen::VectorXd> out) {
        for (std::size_t i = first; i < end; ++i)
          terms(i, [&](Eigen::Index q, double a) {
            out(q) += a;
            out(cells + q) += std::abs(a);
          });
      },
      totals_);
  sum_blocks(
      b, cells,
      [&](std::size_t first, std::size_t end, Eigen::Ref<Eigen::VectorXd> out) {
        for (std::size_t i = first; i < end; ++i)
          terms(i, [&](Eigen::Index q, double a) {
            if (!dominates(q, a)) out(q) += a;
          });
      },
      rest_);
}

// Every baseline but the optimal one is a scalar per step that does not depend on the
// scores, so g = sum_t weight_t s_t is one backward pass with weighted upstreams:
//   reinforce: weight = R_i - b_i over episode i (b_i: 0, the leave-one-out mean, V(s_0, 0))
//   gpomdp:    weight_k = sum_{t >= k} (gamma^t r_t - b_t) (none, mean; t up to H' with the
//              padding of ended episodes, whose b_t still counts) or gamma^k (G_k - V_k) (value).
void PolicyGradientEstimator::weighted_steps(const Eigen::VectorXd& theta, const Batch& b,
                                             const Eigen::VectorXd* values, Eigen::VectorXd& g) {
  const std::size_t n = b.episodes();
  const bool gpomdp = settings_.estimator == GradientEstimator::gpomdp;
  const BaselineKind kind = settings_.baseline;
  const bool mean = kind == BaselineKind::mean && n > 1;
  weights_.resize(static_cast<Eigen::Index>(b.timesteps()));
  const auto h = static_cast<Eigen::Index>(longest_);
  if (mean && gpomdp)  // cell t: gamma^t r_{i,t}, ended episodes adding zero
    leave_one_out_sums(b, h, [&](std::size_t i, const auto& visit) {
      double discount = 1.0;
      for (std::size_t t = 0; t < b.length(i); ++t, discount *= gamma_)
        visit(static_cast<Eigen::Index>(t),
              discount * b.rewards(static_cast<Eigen::Index>(b.offsets[i] + t)));
    });
  else if (mean)  // one cell: R_i (on every rank; summed in block order all the same)
    leave_one_out_sums(
        b, 1, [&](std::size_t i, const auto& visit) { visit(0, b.returns(static_cast<Eigen::Index>(i))); });
  if (gpomdp && kind == BaselineKind::value) returns_to_go(b, gamma_, to_go_);
  const double others = static_cast<double>(n - 1);
  for (std::size_t i = layout_.first_episode; i < layout_.last_episode; ++i) {
    const auto first = static_cast<Eigen::Index>(b.offsets[i]), len = static_cast<Eigen::Index>(b.length(i));
    if (len == 0) continue;
    if (!gpomdp) {
      const double r = b.returns(static_cast<Eigen::Index>(i));
      double baseline = 0.0;
      if (mean) baseline = leave_out(0, r) / others;
      if (kind == BaselineKind::value) baseline = (*values)(first);
      weights_.segment(first, len).setConstant(r - baseline);
      continue;
    }
    if (kind == BaselineKind::value) {
      double discount = 1.0;
      for (Eigen::Index t = 0; t < len; ++t, discount *= gamma_)
        weights_(first + t) = discount * (to_go_(first + t) - (*values)(first + t));
      continue;
    }
    // The discounted rewards, then their suffix sums minus the baselines' (mean: b_t of
    // the others' rewards, over every t < H').
    double discount = 1.0;
    for (Eigen::Index t = 0; t < len; ++t, discount *= gamma_)
      weights_(first + t) = discount * b.rewards(first + t);
    double suffix = 0.0;
    for (Eigen::Index t = (mean ? h : len) - 1; t >= 0; --t) {
      const double r = t < len ? weights_(first + t) : 0.0;
      suffix += mean ? r - leave_out(t, r) / others : r;
      if (t < len) weights_(first + t) = suffix;
    }
  }
  upstream(b, true);
  policy_.backward(theta, b.observations, upstream_, g);
}

void PolicyGradientEstimator::reinforce_optimal(const Eigen::VectorXd& theta, const Batch& b,
                                                Eigen::VectorXd& g) {
  const Eigen::Index p = theta.size();
  const std::size_t n = b.episodes(), first_episode = layout_.first_episode;
  // S_i = sum_t s_t for this rank's episodes.
  upstream(b, false);
  segments_.assign(b.offsets.begin() + static_cast<std::ptrdiff_t>(first_episode),
                   b.offsets.begin() + static_cast<std::ptrdiff_t>(layout_.last_episode) + 1);
  scores_.setZero(p, static_cast<Eigen::Index>(layout_.last_episode - first_episode));
  policy_.backward_segments(theta, b.observations, upstream_, segments_, scores_);
  const auto score = [&](std::size_t i, Eigen::Index j) {
    return scores_(j, static_cast<Eigen::Index>(i - first_episode));
  };
  // b_j for episode i = (sum_{k != i} S_kj^2 R_k) / (sum_{k != i} S_kj^2): cells j, p + j.
  if (n > 1)
    leave_one_out_sums(b, 2 * p, [&](std::size_t i, const auto& visit) {
      const double r = b.returns(static_cast<Eigen::Index>(i));
      for (Eigen::Index j = 0; j < p; ++j) {
        const double sq = score(i, j) * score(i, j);
        visit(j, sq * r);
        visit(p + j, sq);
      }
    });
  sum_blocks(
      b, p,
      [&](std::size_t first, std::size_t end, Eigen::Ref<Eigen::VectorXd> out) {
        for (std::size_t i = first; i < end; ++i) {
          const double r = b.returns(static_cast<Eigen::Index>(i));
          for (Eigen::Index j = 0; j < p; ++j) {
            const double s = score(i, j), sq = s * s;
            double baseline = 0.0;
            if (n > 1) {
              const double d = leave_out(p + j, sq);
              baseline = d > 0.0 ? leave_out(j, sq * r) / d : 0.0;
            }
            out(j) += s * (r - baseline);
          }
        }
      },
      g);
}

void PolicyGradientEstimator::gpomdp_optimal(const Eigen::VectorXd& theta, const Batch& b,
                                             Eigen::VectorXd& g) {
  const Eigen::Index p = theta.size(), h = static_cast<Eigen::Index>(longest_);
  const std::size_t n = b.episodes();
  // Per-step scores s_t at this rank's columns: the backward pass of each column alone.
  upstream(b, false);
  segments_.resize(static_cast<std::size_t>(end_column_ - first_column_) + 1);
  for (std::size_t k = 0; k < segments_.size(); ++k)
    segments_[k] = static_cast<std::size_t>(first_column_) + k;
  scores_.setZero(p, end_column_ - first_column_);
  policy_.backward_segments(theta, b.observations, upstream_, segments_, scores_);
  // scores_ becomes the cumulative scores c_t = sum_{k<=t} s_k within each episode, and
  // weights_ the discounted rewards gamma^t r_t, at this rank's columns.
  weights_.resize(static_cast<Eigen::Index>(b.timesteps()));
  for (std::size_t i = layout_.first_episode; i < layout_.last_episode; ++i) {
    const auto first = static_cast<Eigen::Index>(b.offsets[i]), len = static_cast<Eigen::Index>(b.length(i));
    double discount = 1.0;
    for (Eigen::Index t = 0; t < len; ++t, discount *= gamma_) {
      if (t > 0) scores_.col(first + t - first_column_) += scores_.col(first + t - 1 - first_column_);
      weights_(first + t) = discount * b.rewards(first + t);
    }
  }
  // Walks episode i over t < H': visit(t, c_t, gamma^t r_t), ended episodes absorbed
  // (scores frozen, no reward).
  const auto walk = [&](std::size_t i, const auto& visit) {
    const auto first = static_cast<Eigen::Index>(b.offsets[i]), len = static_cast<Eigen::Index>(b.length(i));
    if (len == 0) return;
    for (Eigen::Index t = 0; t < h; ++t) {
      const Eigen::Index col = first + std::min(t, len - 1);
      visit(t, &scores_(0, col - first_column_), t < len ? weights_(col) : 0.0);
    }
  };
  // Cells t p + j: c_{t,j}^2 gamma^t r_t; cells P H' + t p + j: c_{t,j}^2.
  const Eigen::Index half = p * h;
  if (n > 1)
    leave_one_out_sums(b, 2 * half, [&](std::size_t i, const auto& visit) {
      walk(i, [&](Eigen::Index t, const double* c, double r) {
        for (Eigen::Index j = 0; j < p; ++j) {
          visit(t * p + j, c[j] * c[j] * r);
          visit(half + t * p + j, c[j] * c[j]);
        }
      });
    });
  sum_blocks(
      b, p,
      [&](std::size_t first, std::size_t end, Eigen::Ref<Eigen::VectorXd> out) {
        for (std::size_t i = first; i < end; ++i)
          walk(i, [&](Eigen::Index t, const double* c, double r) {
            for (Eigen::Index j = 0; j < p; ++j) {
              const double sq = c[j] * c[j];
              double baseline = 0.0;
              if (n > 1) {
                const double d = leave_out(half + t * p + j, sq);
                baseline = d > 0.0 ? leave_out(t * p + j, sq * r) / d : 0.0;
              }
              out(j) += c[j] * (r - baseline);
            }
          });
      },
      g);
}

namespace {
const AlgorithmComponents& checked(const ReinforceSettings& s, const AlgorithmComponents& c) {
  validate_components("reinforce", Reinforce::spec(), c);
  if (s.baseline == BaselineKind::value && !c.value_function)
    throw std::invalid_argument("reinforce: baseline = \"value\" needs a [value_function]");
  return c;
}
}  // namespace

bool Reinforce::distribute(Communicator* communicator) {
  communicator_ = communicator;
  estimator_.set_communicator(communicator);
  return true;
}

Reinforce::Reinforce(const Params& settings, const AlgorithmComponents& components)
    : Reinforce(settings_schema().read(settings), components) {}

Reinforce::Reinforce(const ReinforceSettings& settings, const AlgorithmComponents& components)
    : settings_(settings),
      components_(checked(settings, components)),
      estimator_(*components.policy, settings, components.gamma, components.make_policy, components.pool) {
  set_parameters(components.initial_parameters);
  components_.step_rule->begin_phase(static_cast<std::size_t>(theta_.size()));
}

void Reinforce::set_parameters(const Eigen::VectorXd& x) {
  if (x.size() != static_cast<Eigen::Index>(components_.policy->parameter_count()))
    throw std::invalid_argument("reinforce: theta has " + std::to_string(x.size()) + " entries, the policy " +
                                std::to_string(components_.policy->parameter_count()));
  theta_ = x;
}

IterationReport Reinforce::update(const Batch& batch) {
  IterationReport report;
  if (batch.episodes() == 0) {
    report.events.push_back("empty batch; parameters unchanged");
    return report;
  }
  const bool critic = settings_.baseline == BaselineKind::value;
  if (critic) {
    // V at this rank's steps; the fit after the step sums its rounds over the ranks.
    episode_time_steps(batch, time_steps_);
    critic_sums_.set_layout(batch, communicator_);
    predict_values(*components_.value_function, critic_sums_, batch, time_steps_, values_);
  }
  estimator_.estimate(theta_, batch, critic ? &values_ : nullptr, gradient_);
  theta_ = gradient_step(*components_.step_rule, theta_, gradient_, report);
  if (critic) {
    returns_to_go(batch, components_.gamma, targets_);
    Rng rng = Rng::derive(components_.seed, updates_, 0, critic_stream);
    fit_value_function(*components_.value_function, critic_sums_, batch, time_steps_, targets_, rng);
  }
  ++updates_;
  return report;
}

Eigen::VectorXd Reinforce::state() const {
  StateWriter w;
  w.value(static_cast<double>(updates_)).block(components_.step_rule->state());
  w.block(components_.value_function ? components_.value_function->state() : Eigen::VectorXd());
  return w.done();
}

void Reinforce::restore(const Eigen::VectorXd& state) {
  StateReader r(state, "reinforce");
  const double updates = r.value();
  const Eigen::VectorXd step = r.block(), critic = r.block();
  r.finish();
  updates_ = static_cast<std::uint64_t>(updates);
  components_.step_rule->restore(step);
  if (components_.value_function && critic.size() > 0) components_.value_function->restore(critic);
}

}  // namespace pois
