#include "algorithms/policy_gradient/reinforce.hpp"

#include <algorithm>
#include <pois/gaussian.hpp>
#include <stdexcept>
#include <string>

#include "algorithms/shared/advantages.hpp"
#include "algorithms/shared/gradient_step.hpp"
#include "algorithms/shared/packed_state.hpp"
#include "algorithms/shared/random_streams.hpp"
#include "algorithms/shared/value_fit.hpp"

namespace pois {

ParamSchema reinforce_schema() {
  return ParamSchema()
      .choice("estimator", "gpomdp", {"gpomdp", "reinforce"},
              "G(PO)MDP (each reward weighted by the scores before it) or REINFORCE (by the whole episode's)")
      .choice(
          "baseline", "optimal", {"optimal", "mean", "none", "value"},
          "per-component variance-minimising baseline, the batch mean, none, or the [value_function] critic");
}

ReinforceSettings read_reinforce_settings(const Params& p) {
  ReinforceSettings s;
  if (p.contains("estimator"))
    s.estimator =
        p.string("estimator") == "reinforce" ? GradientEstimator::reinforce : GradientEstimator::gpomdp;
  if (p.contains("baseline")) {
    const std::string& b = p.string("baseline");
    s.baseline = b == "mean"    ? BaselineKind::mean
                 : b == "none"  ? BaselineKind::none
                 : b == "value" ? BaselineKind::value
                                : BaselineKind::optimal;
  }
  return s;
}

void leave_out_baselines(BaselineKind kind, const Eigen::MatrixXd& scores, const Eigen::VectorXd& values,
                         Eigen::Index group, Eigen::MatrixXd& out) {
  const Eigen::Index p = scores.rows(), n = scores.cols();
  out.setZero(p, n);
  if (kind != BaselineKind::optimal && kind != BaselineKind::mean) return;
  const Eigen::MatrixXd squares = scores.cwiseAbs2();
  const Eigen::VectorXd num = squares * values, den = squares.rowwise().sum();
  const double total = values.sum();
  for (Eigen::Index lo = 0; lo < n; lo += group) {
    const Eigen::Index size = std::min(group, n - lo);
    if (size == n) continue;  // nobody left to estimate from
    if (kind == BaselineKind::mean) {
      out.middleCols(lo, size).setConstant((total - values.segment(lo, size).sum()) /
                                           static_cast<double>(n - size));
      continue;
    }
    const Eigen::VectorXd g_num = squares.middleCols(lo, size) * values.segment(lo, size);
    const Eigen::VectorXd g_den = squares.middleCols(lo, size).rowwise().sum();
    for (Eigen::Index j = 0; j < p; ++j) {
      const double d = den(j) - g_den(j);
      out.block(j, lo, 1, size).setConstant(d > 0.0 ? (num(j) - g_num(j)) / d : 0.0);
    }
  }
}

PolicyGradientEstimator::PolicyGradientEstimator(ActionPolicy& policy, const ReinforceSettings& settings,
                                                 double gamma, ParallelPolicy::Factory make_policy,
                                                 WorkerPool* pool)
    : settings_(settings), gamma_(gamma), policy_(policy, std::move(make_policy), pool) {}

void PolicyGradientEstimator::estimate(const Eigen::VectorXd& theta, const Batch& b,
                                       const Eigen::VectorXd* values, Eigen::VectorXd& g) {
  const Eigen::Index p = theta.size(), t_total = static_cast<Eigen::Index>(b.timesteps());
  const std::size_t n = b.episodes();
  const Eigen::Index a = b.actions.rows();
  g.setZero(p);
  if (n == 0) return;
  // Per-step scores s_t (P x T): the backward pass of d log pi / d dist at each column alone.
  policy_.reserve(t_total);
  distribution_.resize(2 * a, t_total);
  policy_.forward(theta, b.observations, distribution_);
  upstream_.setZero(2 * a, t_total);
  for (Eigen::Index c = 0; c < t_total; ++c)
    gaussian::add_log_density_gradient(distribution_.col(c).data(), b.actions.col(c).data(), a, 1.0,
                                       upstream_.col(c).data());
  unit_segments_.resize(static_cast<std::size_t>(t_total) + 1);
  for (std::size_t k = 0; k < unit_segments_.size(); ++k) unit_segments_[k] = k;
  scores_.setZero(p, t_total);
  policy_.backward_segments(theta, b.observations, upstream_, unit_segments_, scores_);
  const double inv_n = 1.0 / static_cast<double>(n);

  if (settings_.baseline == BaselineKind::value) {
    // Reward-to-go form: the state-dependent baseline keeps the estimate unbiased.
    Eigen::VectorXd to_go;
    returns_to_go(b, gamma_, to_go);
    for (std::size_t i = 0; i < n; ++i) {
      double discount = 1.0;
      const auto first = static_cast<Eigen::Index>(b.offsets[i]);
      for (std::size_t k = b.offsets[i]; k < b.offsets[i + 1]; ++k, discount *= gamma_) {
        const auto c = static_cast<Eigen::Index>(k);
        if (settings_.estimator == GradientEstimator::gpomdp)
          g += (discount * (to_go(c) - (*values)(c))) * scores_.col(c);
        else
          g += (b.returns(static_cast<Eigen::Index>(i)) - (*values)(first)) * scores_.col(c);
      }
    }
    g *= inv_n;
    return;
  }

  if (settings_.estimator == GradientEstimator::reinforce) {
    Eigen::MatrixXd total(p, static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i)
      total.col(static_cast<Eigen::Index>(i)) =
          scores_.middleCols(static_cast<Eigen::Index>(b.offsets[i]), static_cast<Eigen::Index>(b.length(i)))
              .rowwise()
              .sum();
    const Eigen::VectorXd& r = b.returns;
    leave_out_baselines(settings_.baseline, total, r, 1, baselines_);
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      g.array() += total.col(c).array() * (r(c) - baselines_.col(c).array());
    }
    g *= inv_n;
    return;
  }

  // G(PO)MDP: cumulative scores c_i (P x N), advanced one step at a time over all episodes.
  std::size_t longest = 0;
  for (std::size_t i = 0; i < n; ++i) longest = std::max(longest, b.length(i));
  Eigen::MatrixXd cumulative = Eigen::MatrixXd::Zero(p, static_cast<Eigen::Index>(n));
  Eigen::VectorXd reward(static_cast<Eigen::Index>(n));
  double discount = 1.0;
  for (std::size_t t = 0; t < longest; ++t, discount *= gamma_) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto col = static_cast<Eigen::Index>(i);
      if (t < b.length(i)) {
        const auto c = static_cast<Eigen::Index>(b.offsets[i] + t);
        cumulative.col(col) += scores_.col(c);
        reward(col) = discount * b.rewards(c);
      } else {
        reward(col) = 0.0;  // absorbed: no reward, scores frozen
      }
    }
    leave_out_baselines(settings_.baseline, cumulative, reward, 1, baselines_);
    for (std::size_t i = 0; i < n; ++i) {
      const auto col = static_cast<Eigen::Index>(i);
      g.array() += cumulative.col(col).array() * (reward(col) - baselines_.col(col).array());
    }
  }
  g *= inv_n;
}

namespace {
const AlgorithmComponents& checked(const ReinforceSettings& s, const AlgorithmComponents& c) {
  validate_components(*find_algorithm("reinforce"), c);
  if (s.baseline == BaselineKind::value && !c.value_function)
    throw std::invalid_argument("reinforce: baseline = \"value\" needs a [value_function]");
  return c;
}
}  // namespace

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
  BlockSums critic_sums;
  if (critic) {
    episode_time_steps(batch, time_steps_);
    critic_sums.set_layout(batch, nullptr);
    predict_values(*components_.value_function, critic_sums, batch, time_steps_, values_);
  }
  estimator_.estimate(theta_, batch, critic ? &values_ : nullptr, gradient_);
  theta_ = gradient_step(*components_.step_rule, theta_, gradient_, report);
  if (critic) {
    returns_to_go(batch, components_.gamma, targets_);
    Rng rng = Rng::derive(components_.seed, updates_, 0, critic_stream);
    fit_value_function(*components_.value_function, critic_sums, batch, time_steps_, targets_, rng);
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
