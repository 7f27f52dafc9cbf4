#include "ppo.hpp"

#include <algorithm>
#include <cmath>
#include <pois/gaussian.hpp>
#include <span>
#include <stdexcept>
#include <string>

#include "pois/algorithms/packed_state.hpp"
#include "pois/algorithms/random_streams.hpp"
#include "pois/algorithms/slots.hpp"
#include "pois/algorithms/validate_components.hpp"

namespace pois {

const SettingsSchema<PpoSettings>& Ppo::settings_schema() {
  using S = PpoSettings;
  static const SettingsSchema<S> schema =
      SettingsSchema<S>()
          .real("clip", &S::clip, "epsilon of the clipped ratio, clip(r, 1 - epsilon, 1 + epsilon)")
          .range(0.0, 1.0, true, true)
          .integer("epochs", &S::epochs, "passes over each batch")
          .range(1, 1e4)
          .integer("minibatch", &S::minibatch, "time steps per Adam step")
          .range(1, 1e8)
          .real("learning_rate", &S::learning_rate, "Adam step size")
          .greater_than(0.0)
          .real("adam_beta1", &S::adam_beta1, "Adam: decay of the first-moment estimate")
          .range(0.0, 1.0, false, true)
          .real("adam_beta2", &S::adam_beta2, "Adam: decay of the second-moment estimate")
          .range(0.0, 1.0, false, true)
          .real("adam_epsilon", &S::adam_epsilon, "Adam: added to the root of the second moment")
          .greater_than(0.0)
          .real("gae_lambda", &S::gae_lambda, "lambda of generalised advantage estimation")
          .range(0.0, 1.0, false, false)
          .boolean("normalize_advantages", &S::normalize_advantages,
                   "standardise the advantages of each batch");
  return schema;
}

AlgorithmSpec Ppo::spec() {
  AlgorithmSpec a;
  a.behaviour = Behaviour::action_based;
  a.settings = settings_schema().params();
  a.slots = {slots::gaussian_policy(),
             slots::critic("mlp", "critic V(s, t) for the advantages (GAE), fitted each batch")};
  // Its own names for what the common columns mean for POIS (issue 27, item 1).
  a.columns = {
      {"clipped_objective", "the clipped surrogate over the batch's steps at the accepted policy"},
      {"clipped_objective_start", "the clipped surrogate at the behavioural policy (0 up to rounding)"},
      {"clip_fraction", "share of the batch's steps whose ratio at the accepted policy is clipped"},
      {"approx_kl", "mean of log pi_old - log pi_new over the batch's steps at the accepted policy"}};
  return a;
}

double clipped_sum(const Eigen::Ref<const Eigen::MatrixXd>& dist,
                   const Eigen::Ref<const Eigen::MatrixXd>& actions,
                   const Eigen::Ref<const Eigen::VectorXd>& log_old,
                   const Eigen::Ref<const Eigen::VectorXd>& advantages, double clip, double weight,
                   Eigen::Ref<Eigen::MatrixXd>* upstream) {
  const Eigen::Index m = dist.cols(), a = actions.rows();
  double sum = 0.0;
  for (Eigen::Index c = 0; c < m; ++c) {
    const double r =
        std::exp(gaussian::log_density(dist.col(c).data(), actions.col(c).data(), a) - log_old(c));
    const double adv = advantages(c);
    const double clipped = std::clamp(r, 1.0 - clip, 1.0 + clip);
    sum += std::min(r * adv, clipped * adv);
    // The unclipped branch is the minimum (and carries the gradient) unless the ratio has
    // left the interval in the direction the advantage rewards.
    const bool active = adv >= 0.0 ? r < 1.0 + clip : r > 1.0 - clip;
    if (upstream && active && adv != 0.0)
      gaussian::add_log_density_gradient(dist.col(c).data(), actions.col(c).data(), a, adv * r * weight,
                                         upstream->col(c).data());
  }
  return sum;
}

double clipped_objective(const Eigen::MatrixXd& dist, const Eigen::MatrixXd& actions,
                         const Eigen::VectorXd& log_old, const Eigen::VectorXd& advantages, double clip,
                         Eigen::MatrixXd* upstream) {
  const Eigen::Index m = dist.cols();
  if (m == 0) return 0.0;
  const double inv_m = 1.0 / static_cast<double>(m);
  if (!upstream) return clipped_sum(dist, actions, log_old, advantages, clip, inv_m, nullptr) * inv_m;
  Eigen::Ref<Eigen::MatrixXd> up(*upstream);
  return clipped_sum(dist, actions, log_old, advantages, clip, inv_m, &up) * inv_m;
}

namespace {
const AlgorithmComponents& checked(const AlgorithmComponents& c) {
  validate_components("ppo", Ppo::spec(), c);
  return c;
}
}  // namespace

Ppo::Ppo(const Params& settings, const AlgorithmComponents& components)
    : Ppo(settings_schema().read(settings), components) {}

Ppo::Ppo(const PpoSettings& settings, const AlgorithmComponents& components)
    : settings_(settings),
      components_(checked(components)),
      policy_(*components.policy, components.make_policy, components.pool),
      adam_(settings.adam(), static_cast<Eigen::Index>(components.policy->parameter_count())) {
  set_parameters(components.initial_parameters);
}

void Ppo::set_parameters(const Eigen::VectorXd& x) {
  if (x.size() != static_cast<Eigen::Index>(components_.policy->parameter_count()))
    throw std::invalid_argument("ppo: theta has " + std::to_string(x.size()) + " entries, the policy " +
                                std::to_string(components_.policy->parameter_count()));
  theta_ = x;
}

double Ppo::objective(const Batch& b) {
  Eigen::VectorXd total = Eigen::VectorXd::Zero(1);
  sums_.sum_all(
      1,
      [&](Eigen::Index first, Eigen::Index count, Eigen::Ref<Eigen::VectorXd> out) {
        out(0) += clipped_sum(dist_.middleCols(first, count), b.actions.middleCols(first, count),
                              log_old_.segment(first, count), critic_.advantages.segment(first, count),
                              settings_.clip, 0.0, nullptr);
      },
      total);
  return total(0) / static_cast<double>(b.timesteps());
}

std::vector<double> Ppo::accepted_diagnostics(const Batch& b) {
  const Eigen::Index a = b.actions.rows();
  Eigen::VectorXd totals = Eigen::VectorXd::Zero(2);
  sums_.sum_all(
      2,
      [&](Eigen::Index first, Eigen::Index count, Eigen::Ref<Eigen::VectorXd> out) {
        for (Eigen::Index c = first; c < first + count; ++c) {
          const double log_new = gaussian::log_density(dist_.col(c).data(), b.actions.col(c).data(), a);
          const double r = std::exp(log_new - log_old_(c));
          if (r < 1.0 - settings_.clip || r > 1.0 + settings_.clip) out(0) += 1.0;
          out(1) += log_old_(c) - log_new;
        }
      },
      totals);
  const double t = static_cast<double>(b.timesteps());
  return {totals(0) / t, totals(1) / t};
}

IterationReport Ppo::update(const Batch& b) {
  IterationReport report;
  if (b.episodes() == 0) {
    report.events.push_back("empty batch; parameters unchanged");
    return report;
  }
  const std::uint64_t iteration = updates_++;
  sums_.set_layout(b, communicator_);
  critic_advantages(*components_.value_function, sums_, b, components_.gamma, settings_.gae_lambda,
                    settings_.normalize_advantages, components_.seed, iteration, critic_);
  if (!all_finite(sums_, critic_.advantages)) {
    ++report.rollbacks;
    report.events.push_back("non-finite advantages (critic predictions); policy unchanged");
    return report;
  }
  const Eigen::Index t = static_cast<Eigen::Index>(b.timesteps()), a = b.actions.rows(),
                     s = b.observations.rows();
  policy_.reserve(t);
  policy_.set_layout(b, communicator_);
  dist_.resize(2 * a, t);
  policy_.forward(theta_, b.observations, dist_);
  log_old_.resize(t);
  for (Eigen::Index c = sums_.first_column(); c < sums_.end_column(); ++c)
    log_old_(c) = gaussian::log_density(dist_.col(c).data(), b.actions.col(c).data(), a);
  const double objective_start = objective(b);
  report.columns = {IterationReport::nan, objective_start};  // a rolled-back update keeps the start

  const Eigen::VectorXd theta0 = theta_;
  order_.resize(static_cast<std::size_t>(t));
  const Eigen::Index capacity = std::min<Eigen::Index>(settings_.minibatch, t);
  mb_obs_.resize(s, capacity);
  mb_actions_.resize(a, capacity);
  mb_dist_.resize(2 * a, capacity);
  mb_upstream_.resize(2 * a, capacity);
  mb_log_old_.resize(capacity);
  mb_adv_.resize(capacity);
  ActionPolicy& policy = *components_.policy;
  int steps = 0;
  for (int epoch = 0; epoch < settings_.epochs; ++epoch) {
    for (Eigen::Index c = 0; c < t; ++c) order_[static_cast<std::size_t>(c)] = c;
    // Fisher-Yates from the run's seed: the same shuffles for any threads, lanes or ranks.
    Rng rng = Rng::derive(components_.seed, iteration, static_cast<std::uint64_t>(epoch), minibatch_stream);
    for (std::size_t i = order_.size(); i > 1; --i) {
      const auto j = static_cast<std::size_t>(rng.next() % i);
      std::swap(order_[i - 1], order_[j]);
    }
    for (Eigen::Index start = 0; start < t; start += settings_.minibatch) {
      const Eigen::Index m = std::min<Eigen::Index>(settings_.minibatch, t - start);
      const double inv_m = 1.0 / static_cast<double>(m);
      // The gradient of the minibatch's objective: each block's members (this rank's
      // blocks only) in one forward and backward pass, the blocks' partials in block order.
      gradient_.setZero(theta_.size());
      sums_.sum_over(
          std::span<const Eigen::Index>(order_.data() + start, static_cast<std::size_t>(m)), theta_.size(),
          [&](std::span<const Eigen::Index> members, Eigen::Ref<Eigen::VectorXd> out) {
            const auto k = static_cast<Eigen::Index>(members.size());
            for (Eigen::Index j = 0; j < k; ++j) {
              const Eigen::Index c = members[static_cast<std::size_t>(j)];
              mb_obs_.col(j) = b.observations.col(c);
              mb_actions_.col(j) = b.actions.col(c);
              mb_log_old_(j) = log_old_(c);
              mb_adv_(j) = critic_.advantages(c);
            }
            policy.forward(theta_, mb_obs_.leftCols(k), mb_dist_.leftCols(k));
            Eigen::Ref<Eigen::MatrixXd> upstream = mb_upstream_.leftCols(k);
            upstream.setZero();
            clipped_sum(mb_dist_.leftCols(k), mb_actions_.leftCols(k), mb_log_old_.head(k), mb_adv_.head(k),
                        settings_.clip, inv_m, &upstream);
            policy.backward(theta_, mb_obs_.leftCols(k), upstream, out);
          },
          gradient_);
      if (!gradient_.allFinite()) {
        ++report.rollbacks;
        report.events.push_back("non-finite minibatch gradient; the batch's update was rolled back");
        theta_ = theta0;
        return report;
      }
      adam_.ascend(theta_, gradient_);
      ++steps;
    }
  }
  policy_.forward(theta_, b.observations, dist_);
  const double objective_after = objective(b);
  if (!std::isfinite(objective_after) || !theta_.allFinite()) {
    ++report.rollbacks;
    report.events.push_back("non-finite objective after the epochs; the batch's update was rolled back");
    theta_ = theta0;
    return report;
  }
  report.columns = accepted_diagnostics(b);  // [clipped_objective, clipped_objective_start, ...]
  report.columns.insert(report.columns.begin(), {objective_after, objective_start});
  report.step_size = (theta_ - theta0).norm();
  report.offline_iterations = settings_.epochs;
  report.evaluations = steps;
  return report;
}

Eigen::VectorXd Ppo::state() const {
  return StateWriter()
      .value(static_cast<double>(updates_))
      .block(adam_.state())
      .block(components_.value_function->state())
      .done();
}

void Ppo::restore(const Eigen::VectorXd& state) {
  StateReader r(state, "ppo");
  const double updates = r.value();
  const Eigen::VectorXd adam = r.block(), critic = r.block();
  r.finish();
  adam_.restore(adam);
  updates_ = static_cast<std::uint64_t>(updates);
  if (critic.size() > 0) components_.value_function->restore(critic);
}

}  // namespace pois
