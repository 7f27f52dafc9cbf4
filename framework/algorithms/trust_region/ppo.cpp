#include "algorithms/trust_region/ppo.hpp"

#include <algorithm>
#include <cmath>
#include <pois/gaussian.hpp>
#include <stdexcept>
#include <string>

#include "algorithms/shared/packed_state.hpp"
#include "algorithms/shared/random_streams.hpp"

namespace pois {

ParamSchema ppo_schema() {
  const PpoSettings d;
  return ParamSchema()
      .real("clip", d.clip, "epsilon of the clipped ratio, clip(r, 1 - epsilon, 1 + epsilon)")
      .range(0.0, 1.0, true, true)
      .integer("epochs", d.epochs, "passes over each batch")
      .at_least(1)
      .integer("minibatch", d.minibatch, "time steps per Adam step")
      .at_least(1)
      .real("learning_rate", d.adam.learning_rate, "Adam step size")
      .greater_than(0.0)
      .real("adam_beta1", d.adam.beta1, "Adam: decay of the first-moment estimate")
      .range(0.0, 1.0, false, true)
      .real("adam_beta2", d.adam.beta2, "Adam: decay of the second-moment estimate")
      .range(0.0, 1.0, false, true)
      .real("adam_epsilon", d.adam.epsilon, "Adam: added to the root of the second moment")
      .greater_than(0.0)
      .real("gae_lambda", d.gae_lambda, "lambda of generalised advantage estimation")
      .range(0.0, 1.0, false, false)
      .boolean("normalize_advantages", d.normalize_advantages, "standardise the advantages of each batch");
}

PpoSettings read_ppo_settings(const Params& p) {
  PpoSettings s;
  if (p.contains("clip")) s.clip = p.real("clip");
  if (p.contains("epochs")) s.epochs = static_cast<int>(p.integer("epochs"));
  if (p.contains("minibatch")) s.minibatch = static_cast<int>(p.integer("minibatch"));
  if (p.contains("learning_rate")) s.adam.learning_rate = p.real("learning_rate");
  if (p.contains("adam_beta1")) s.adam.beta1 = p.real("adam_beta1");
  if (p.contains("adam_beta2")) s.adam.beta2 = p.real("adam_beta2");
  if (p.contains("adam_epsilon")) s.adam.epsilon = p.real("adam_epsilon");
  if (p.contains("gae_lambda")) s.gae_lambda = p.real("gae_lambda");
  if (p.contains("normalize_advantages")) s.normalize_advantages = p.boolean("normalize_advantages");
  return s;
}

double clipped_objective(const Eigen::MatrixXd& dist, const Eigen::MatrixXd& actions,
                         const Eigen::VectorXd& log_old, const Eigen::VectorXd& advantages, double clip,
                         Eigen::MatrixXd* upstream) {
  const Eigen::Index m = dist.cols(), a = actions.rows();
  if (m == 0) return 0.0;
  const double inv_m = 1.0 / static_cast<double>(m);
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
      gaussian::add_log_density_gradient(dist.col(c).data(), actions.col(c).data(), a, adv * r * inv_m,
                                         upstream->col(c).data());
  }
  return sum * inv_m;
}

namespace {
const AlgorithmComponents& checked(const AlgorithmComponents& c) {
  validate_components(*find_algorithm("ppo"), c);
  return c;
}
}  // namespace

Ppo::Ppo(const PpoSettings& settings, const AlgorithmComponents& components)
    : settings_(settings),
      components_(checked(components)),
      policy_(*components.policy, components.make_policy, components.pool),
      adam_(settings.adam, static_cast<Eigen::Index>(components.policy->parameter_count())) {
  set_parameters(components.initial_parameters);
}

void Ppo::set_parameters(const Eigen::VectorXd& x) {
  if (x.size() != static_cast<Eigen::Index>(components_.policy->parameter_count()))
    throw std::invalid_argument("ppo: theta has " + std::to_string(x.size()) + " entries, the policy " +
                                std::to_string(components_.policy->parameter_count()));
  theta_ = x;
}

IterationReport Ppo::update(const Batch& b) {
  IterationReport report;
  if (b.episodes() == 0) {
    report.events.push_back("empty batch; parameters unchanged");
    return report;
  }
  const std::uint64_t iteration = updates_++;
  critic_advantages(*components_.value_function, b, components_.gamma, settings_.gae_lambda,
                    settings_.normalize_advantages, components_.seed, iteration, critic_);
  if (!critic_.advantages.allFinite()) {
    ++report.rollbacks;
    report.events.push_back("non-finite advantages (critic predictions); policy unchanged");
    return report;
  }
  const Eigen::Index t = static_cast<Eigen::Index>(b.timesteps()), a = b.actions.rows(),
                     s = b.observations.rows();
  policy_.reserve(t);
  dist_.resize(2 * a, t);
  policy_.forward(theta_, b.observations, dist_);
  log_old_.resize(t);
  for (Eigen::Index c = 0; c < t; ++c)
    log_old_(c) = gaussian::log_density(dist_.col(c).data(), b.actions.col(c).data(), a);
  report.bound_start =
      clipped_objective(dist_, b.actions, log_old_, critic_.advantages, settings_.clip, nullptr);

  const Eigen::VectorXd theta0 = theta_;
  order_.resize(static_cast<std::size_t>(t));
  ActionPolicy& policy = *components_.policy;
  int steps = 0;
  for (int epoch = 0; epoch < settings_.epochs; ++epoch) {
    for (Eigen::Index c = 0; c < t; ++c) order_[static_cast<std::size_t>(c)] = c;
    // Fisher-Yates from the run's seed: the same shuffles for any threads or lanes.
    Rng rng = Rng::derive(components_.seed, iteration, static_cast<std::uint64_t>(epoch), minibatch_stream);
    for (std::size_t i = order_.size(); i > 1; --i) {
      const auto j = static_cast<std::size_t>(rng.next() % i);
      std::swap(order_[i - 1], order_[j]);
    }
    for (Eigen::Index start = 0; start < t; start += settings_.minibatch) {
      const Eigen::Index m = std::min<Eigen::Index>(settings_.minibatch, t - start);
      mb_obs_.resize(s, m);
      mb_actions_.resize(a, m);
      mb_dist_.resize(2 * a, m);
      mb_log_old_.resize(m);
      mb_adv_.resize(m);
      for (Eigen::Index k = 0; k < m; ++k) {
        const Eigen::Index c = order_[static_cast<std::size_t>(start + k)];
        mb_obs_.col(k) = b.observations.col(c);
        mb_actions_.col(k) = b.actions.col(c);
        mb_log_old_(k) = log_old_(c);
        mb_adv_(k) = critic_.advantages(c);
      }
      policy.forward(theta_, mb_obs_, mb_dist_);
      mb_upstream_.setZero(2 * a, m);
      clipped_objective(mb_dist_, mb_actions_, mb_log_old_, mb_adv_, settings_.clip, &mb_upstream_);
      gradient_.setZero(theta_.size());
      policy.backward(theta_, mb_obs_, mb_upstream_, gradient_);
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
  const double objective =
      clipped_objective(dist_, b.actions, log_old_, critic_.advantages, settings_.clip, nullptr);
  if (!std::isfinite(objective) || !theta_.allFinite()) {
    ++report.rollbacks;
    report.events.push_back("non-finite objective after the epochs; the batch's update was rolled back");
    theta_ = theta0;
    return report;
  }
  report.bound = objective;
  report.estimate = objective;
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
