#include "trpo.hpp"

#include <cmath>
#include <limits>
#include <pois/gaussian.hpp>
#include <stdexcept>
#include <string>

#include "pois/algorithms/conjugate_gradient.hpp"
#include "pois/algorithms/packed_state.hpp"
#include "pois/algorithms/slots.hpp"
#include "pois/algorithms/validate_components.hpp"

namespace pois {

const SettingsSchema<TrpoSettings>& Trpo::settings_schema() {
  using S = TrpoSettings;
  static const SettingsSchema<S> schema =
      SettingsSchema<S>()
          .real("max_kl", &S::max_kl, "trust region: mean KL(old || new) over the batch's states at most")
          .greater_than(0.0)
          .integer("cg_iterations", &S::cg_iterations, "conjugate-gradient iterations for F^-1 g")
          .range(1, 1e4)
          .real("cg_damping", &S::cg_damping, "ridge added to the Fisher in the products")
          .at_least(0.0)
          .real("backtrack_ratio", &S::backtrack_ratio,
                "line search: step multiplied by this after each rejection")
          .range(0.0, 1.0, true, true)
          .integer("max_backtracks", &S::max_backtracks, "line search: candidates tried at most")
          .range(1, 1e4)
          .real("gae_lambda", &S::gae_lambda, "lambda of generalised advantage estimation")
          .range(0.0, 1.0, false, false)
          .boolean("normalize_advantages", &S::normalize_advantages,
                   "standardise the advantages of each batch");
  return schema;
}

AlgorithmSpec Trpo::spec() {
  AlgorithmSpec a;
  a.behaviour = Behaviour::action_based;
  a.settings = settings_schema().params();
  a.slots = {slots::gaussian_policy(),
             slots::divergence("kl", "the trust region's KL (order 1) of the policy's family"),
             slots::critic("linear-feature", "critic V(s, t) for the advantages (GAE)")};
  // Its own names for what the common columns mean for POIS: the surrogate is not a bound,
  // the KL not a Renyi d2 (issue 27, item 1).
  a.columns = {{"surrogate", "L(theta') = mean over the steps of ratio x advantage, at the accepted point"},
               {"surrogate_start", "L at the behavioural theta (0 up to rounding)"},
               {"kl", "mean KL(old || new) over the batch's states at the accepted point"},
               {"backtracks", "line-search candidates rejected (all of them when no step was taken)", true},
               {"cg_residual", "|F x - g|^2 where the conjugate gradient stopped"}};
  return a;
}

namespace {
const AlgorithmComponents& checked(const AlgorithmComponents& c) {
  validate_components("trpo", Trpo::spec(), c);
  if (c.divergence->order() != 1.0)
    throw std::invalid_argument(
        "trpo: the trust region is a KL divergence (order 1); [divergence] has order " +
        std::to_string(c.divergence->order()));
  return c;
}
}  // namespace

Trpo::Trpo(const Params& settings, const AlgorithmComponents& components)
    : Trpo(settings_schema().read(settings), components) {}

Trpo::Trpo(const TrpoSettings& settings, const AlgorithmComponents& components)
    : settings_(settings),
      components_(checked(components)),
      policy_(*components.policy, components.make_policy, components.pool),
      fisher_(policy_) {
  set_parameters(components.initial_parameters);
}

void Trpo::set_parameters(const Eigen::VectorXd& x) {
  if (x.size() != static_cast<Eigen::Index>(components_.policy->parameter_count()))
    throw std::invalid_argument("trpo: theta has " + std::to_string(x.size()) + " entries, the policy " +
                                std::to_string(components_.policy->parameter_count()));
  theta_ = x;
}

void Trpo::prepare(const Batch& b, const Eigen::VectorXd& advantages) {
  batch_ = &b;
  advantages_ = advantages;
  const Eigen::Index t = static_cast<Eigen::Index>(b.timesteps()), a = b.actions.rows();
  sums_.set_layout(b, communicator_);
  first_ = sums_.first_column();
  end_ = sums_.end_column();
  policy_.reserve(t);
  policy_.set_layout(b, communicator_);
  old_dist_.resize(2 * a, t);
  new_dist_.resize(2 * a, t);
  kl_.resize(t);
  log_old_.resize(t);
  policy_.forward(theta_, b.observations, old_dist_);
  upstream_.resize(2 * a, t);
  upstream_.middleCols(first_, end_ - first_).setZero();
  const double inv_t = 1.0 / static_cast<double>(t);
  for (Eigen::Index c = first_; c < end_; ++c) {
    log_old_(c) = gaussian::log_density(old_dist_.col(c).data(), b.actions.col(c).data(), a);
    // At theta' = theta the ratio is 1: dL/d dist_t = A_t / T * d log pi / d dist_t.
    gaussian::add_log_density_gradient(old_dist_.col(c).data(), b.actions.col(c).data(), a,
                                       advantages_(c) * inv_t, upstream_.col(c).data());
  }
  gradient_.setZero(theta_.size());
  policy_.backward(theta_, b.observations, upstream_, gradient_);
  fisher_.prepare(theta_, b.observations, old_dist_, first_, end_);
}

double Trpo::surrogate(const Eigen::VectorXd& candidate) {
  const Batch& b = *batch_;
  const Eigen::Index t = old_dist_.cols(), a = b.actions.rows();
  policy_.forward(candidate, b.observations, new_dist_);
  if (end_ > first_)
    components_.divergence->evaluate(old_dist_.middleCols(first_, end_ - first_),
                                     new_dist_.middleCols(first_, end_ - first_),
                                     kl_.segment(first_, end_ - first_));
  // [sum_t ratio_t A_t; sum_t KL_t], block by block.
  Eigen::VectorXd totals = Eigen::VectorXd::Zero(2);
  sums_.sum_all(
      2,
      [&](Eigen::Index first, Eigen::Index count, Eigen::Ref<Eigen::VectorXd> out) {
        double gain = 0.0, kl = 0.0;
        for (Eigen::Index c = first; c < first + count; ++c) {
          gain += std::exp(gaussian::log_density(new_dist_.col(c).data(), b.actions.col(c).data(), a) -
                           log_old_(c)) *
                  advantages_(c);
          kl += kl_(c);
        }
        out(0) += gain;
        out(1) += kl;
      },
      totals);
  last_kl_ = totals(1) / static_cast<double>(t);
  return totals(0) / static_cast<double>(t);
}

void Trpo::fisher_product(const Eigen::VectorXd& v, Eigen::VectorXd& out) {
  fisher_.product(v, settings_.cg_damping, out);
}

Eigen::VectorXd Trpo::search(IterationReport& report) {
  Eigen::VectorXd x;
  const ConjugateGradientResult cg =
      conjugate_gradient([this](const Eigen::VectorXd& v, Eigen::VectorXd& out) { fisher_product(v, out); },
                         gradient_, settings_.cg_iterations, 1e-10, x);
  if (cg.breakdown)
    report.events.push_back("conjugate gradient met a non-positive curvature; direction truncated");
  // [surrogate, surrogate_start, kl, backtracks, cg_residual]
  constexpr double nan = IterationReport::nan;
  report.columns = {nan, nan, nan, 0.0, cg.residual};
  Eigen::VectorXd fx;
  fisher_product(x, fx);
  const double shs = x.dot(fx);
  report.gradient_norm = std::sqrt(std::max(0.0, gradient_.dot(x)));
  const double l0 = surrogate(theta_);
  report.columns[1] = l0;
  report.evaluations = 1;
  if (!(shs > 0.0) || !std::isfinite(shs) || !x.allFinite()) {
    report.events.push_back("no natural direction (zero or non-finite gradient); policy unchanged");
    return theta_;
  }
  const double scale = std::sqrt(2.0 * settings_.max_kl / shs);
  double fraction = 1.0;
  for (int k = 0; k < settings_.max_backtracks; ++k, fraction *= settings_.backtrack_ratio) {
    Eigen::VectorXd candidate = theta_ + (fraction * scale) * x;
    const double l = surrogate(candidate);
    ++report.evaluations;
    if (std::isfinite(l) && std::isfinite(last_kl_) && l > l0 && last_kl_ <= settings_.max_kl) {
      report.columns[0] = l;
      report.columns[2] = last_kl_;
      report.columns[3] = k;
      report.step_size = fraction * scale;
      report.offline_iterations = 1;
      return candidate;
    }
    if (!std::isfinite(l) || !std::isfinite(last_kl_)) ++report.rollbacks;
  }
  report.columns[0] = l0;
  report.columns[2] = 0.0;
  report.columns[3] = settings_.max_backtracks;
  report.events.push_back(
      "line search found no step that improves the surrogate within max_kl; policy unchanged");
  report.step_size = 0.0;
  return theta_;
}

IterationReport Trpo::update(const Batch& batch) {
  IterationReport report;
  if (batch.episodes() == 0) {
    report.events.push_back("empty batch; parameters unchanged");
    return report;
  }
  sums_.set_layout(batch, communicator_);
  critic_advantages(*components_.value_function, sums_, batch, components_.gamma, settings_.gae_lambda,
                    settings_.normalize_advantages, components_.seed, updates_, critic_);
  ++updates_;
  if (!all_finite(sums_, critic_.advantages)) {
    ++report.rollbacks;
    report.events.push_back("non-finite advantages (critic predictions); policy unchanged");
    return report;
  }
  prepare(batch, critic_.advantages);
  theta_ = search(report);
  return report;
}

Eigen::VectorXd Trpo::state() const {
  return StateWriter().value(static_cast<double>(updates_)).block(components_.value_function->state()).done();
}

void Trpo::restore(const Eigen::VectorXd& state) {
  StateReader r(state, "trpo");
  const double updates = r.value();
  const Eigen::VectorXd critic = r.block();
  r.finish();
  updates_ = static_cast<std::uint64_t>(updates);
  if (critic.size() > 0) components_.value_function->restore(critic);
}

}  // namespace pois
