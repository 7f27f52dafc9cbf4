#include "n_pois.hpp"
#include "pois/algorithms/slots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace pois {

PoisSettings n_pois_defaults() {
  PoisSettings s = p_pois_defaults();
  s.bound = BoundKind::max_ess;
  return s;
}

const SettingsSchema<PoisSettings>& NPois::settings_schema() {
  static const SettingsSchema<PoisSettings> schema = [] {
    SettingsSchema<PoisSettings> s = pois_settings_schema(n_pois_defaults(), false);
    s.choice("grouping", &PoisSettings::grouping, {{"neuron", "neuron"}, {"layer", "layer"}, {"all", "all"}},
             "parameter groups learned apart: each neuron's weights and bias, each layer, or one group");
    return s;
  }();
  return schema;
}

AlgorithmSpec NPois::spec() {
  AlgorithmSpec a;
  a.behaviour = Behaviour::parameter_based;
  a.settings = settings_schema().params();
  a.slots = {
      slots::controller("deterministic controller a = u_theta(s) declaring parameter groups", false),
      slots::hyperpolicy("distribution nu_rho over the controller's parameters, factorising over the groups"),
      slots::divergence("renyi", "exact divergence of the hyperpolicy's family"),
      slots::step({Kind::step_rule, Kind::optimizer}, "parabolic",
                  "offline step rule or optimizer (one phase per group)")};
  return a;
}

namespace {

const PoisSettings& checked(const PoisSettings& s, const AlgorithmComponents& c) {
  check_pois_setup("n-pois", NPois::spec(), s, c);
  return s;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", \"" : "\"") + names[i] + "\"";
  return s;
}

}  // namespace

NPois::NPois(const Params& settings, const AlgorithmComponents& components)
    : NPois(settings_schema().read(settings), components) {}

NPois::NPois(const PoisSettings& settings, const AlgorithmComponents& components)
    : settings_(checked(settings, components)), components_(components) {
  const std::string& grouping = settings_.grouping;
  ParameterDistribution& full = *components.hyperpolicy;
  const std::size_t d = full.dimension();
  const std::vector<std::size_t> group_of = components.controller->parameter_groups(grouping);
  if (group_of.empty())
    throw std::invalid_argument("n-pois: the controller has no grouping \"" + grouping + "\" (it offers " +
                                joined(components.controller->groupings()) + ")");
  if (group_of.size() != d)
    throw std::invalid_argument("n-pois: the controller's groups cover " + std::to_string(group_of.size()) +
                                " parameters, the hyperpolicy samples " + std::to_string(d));
  const std::size_t count = *std::max_element(group_of.begin(), group_of.end()) + 1;
  std::vector<std::vector<std::size_t>> blocks(count);
  for (std::size_t j = 0; j < d; ++j) blocks[group_of[j]].push_back(j);

  std::vector<int> covered(full.parameter_count(), 0);
  groups_.resize(count);
  for (std::size_t m = 0; m < count; ++m) {
    Group& g = groups_[m];
    g.block = std::move(blocks[m]);
    if (g.block.empty())
      throw std::invalid_argument("n-pois: group " + std::to_string(m) + " of grouping \"" + grouping +
                                  "\" is empty");
    g.rho_indices = full.marginal_parameters(g.block);
    if (g.rho_indices.empty())
      throw std::invalid_argument(
          "n-pois: the hyperpolicy does not factorise over parameter groups "
          "(marginal_parameters() is empty)");
    if (count == 1) {
      g.hyperpolicy = &full;  // one group: the hyperpolicy itself
    } else {
      if (!components.make_hyperpolicy)
        throw std::invalid_argument("n-pois: more than one group needs a hyperpolicy factory");
      g.owned = components.make_hyperpolicy(g.block.size());
      g.hyperpolicy = g.owned.get();
    }
    if (g.hyperpolicy->dimension() != g.block.size() ||
        g.hyperpolicy->parameter_count() != g.rho_indices.size())
      throw std::invalid_argument("n-pois: the hyperpolicy over group " + std::to_string(m) +
                                  " does not match its marginal's layout");
    for (std::size_t r : g.rho_indices) {
      if (r >= covered.size() || covered[r]++)
        throw std::invalid_argument("n-pois: the groups' hyperpolicy parameters overlap or are out of range");
    }
    g.surrogate = std::make_unique<PPoisSurrogate>(*g.hyperpolicy, *components.divergence, settings_);
    g.rho.resize(static_cast<Eigen::Index>(g.rho_indices.size()));
  }
  if (std::find(covered.begin(), covered.end(), 0) != covered.end())
    throw std::invalid_argument("n-pois: some hyperpolicy parameters belong to no group");
  set_parameters(components.initial_parameters);
}

void NPois::set_parameters(const Eigen::VectorXd& x) {
  if (x.size() != static_cast<Eigen::Index>(components_.hyperpolicy->parameter_count()))
    throw std::invalid_argument("n-pois: rho has " + std::to_string(x.size()) + " entries, the hyperpolicy " +
                                std::to_string(components_.hyperpolicy->parameter_count()));
  rho_ = x;
}

IterationReport NPois::update(const Batch& batch) {
  IterationReport report;
  const Eigen::Index n = static_cast<Eigen::Index>(batch.episodes());
  if (n == 0) {
    report.events.push_back("empty batch; parameters unchanged");
    return report;
  }
  if (batch.parameters.rows() != static_cast<Eigen::Index>(components_.hyperpolicy->dimension()) ||
      batch.parameters.cols() != n)
    throw std::invalid_argument("n-pois: the batch's parameters must be parameter_dim x N");
  const PhaseLimits limits{settings_.max_offline_iterations, settings_.gradient_tolerance,
                           settings_.improvement_tolerance};
  next_ = rho_;
  const double groups = static_cast<double>(groups_.size());
  double bound = 0.0, bound_start = 0.0, estimate = 0.0, divergence = 0.0, step = 0.0, norm2 = 0.0;
  double ess = std::numeric_limits<double>::infinity();
  std::map<std::string, int> events;
  int fallbacks = 0;
  Eigen::VectorXd joint_log_weights = Eigen::VectorXd::Zero(n);
  bool joint_complete = true;
  for (Group& g : groups_) {
    const auto rows = static_cast<Eigen::Index>(g.block.size());
    g.thetas.resize(rows, n);  // keeps the allocation for the same N
    for (Eigen::Index r = 0; r < rows; ++r)
      g.thetas.row(r) = batch.parameters.row(static_cast<Eigen::Index>(g.block[static_cast<std::size_t>(r)]));
    for (Eigen::Index r = 0; r < g.rho.size(); ++r)
      g.rho(r) = rho_(static_cast<Eigen::Index>(g.rho_indices[static_cast<std::size_t>(r)]));
    g.surrogate->prepare(g.rho, g.thetas, batch.returns);
    IterationReport part;
    const Eigen::VectorXd x =
        run_offline_phase(*g.surrogate, components_.step_rule, components_.optimizer, g.rho, limits, part);
    for (Eigen::Index r = 0; r < x.size(); ++r)
      next_(static_cast<Eigen::Index>(g.rho_indices[static_cast<std::size_t>(r)])) = x(r);
    bound += part.bound / groups;
    bound_start += part.bound_start / groups;
    estimate += part.estimate / groups;
    divergence = std::max(divergence, part.divergence);
    if (!std::isnan(part.ess)) ess = std::min(ess, part.ess);
    if (!std::isnan(part.gradient_norm)) norm2 += part.gradient_norm * part.gradient_norm;
    step += (std::isnan(part.step_size) ? 0.0 : part.step_size) / groups;
    report.offline_iterations = std::max(report.offline_iterations, part.offline_iterations);
    report.evaluations += part.evaluations;
    report.rollbacks += part.rollbacks;
    // The groups factorise the hyperpolicy: the joint weight is the product of theirs.
    if (part.log_weights.size() == n)
      joint_log_weights += part.log_weights;
    else
      joint_complete = false;
    for (const auto& e : part.events) ++events[e];
    if (g.surrogate->natural_fallback()) ++fallbacks;
  }
  report.bound = bound;
  report.bound_start = bound_start;
  report.estimate = estimate;
  report.divergence = divergence;
  report.ess = std::isinf(ess) ? IterationReport::nan : ess;
  report.gradient_norm = std::sqrt(norm2);
  report.step_size = step;
  if (joint_complete) report.log_weights = std::move(joint_log_weights);
  for (const auto& [e, k] : events)
    report.events.push_back(groups_.size() == 1 ? e
                                                : e + " (" + std::to_string(k) + " of " +
                                                      std::to_string(groups_.size()) + " groups)");
  if (fallbacks > 0)
    report.events.push_back("hyperpolicy has no closed-form Fisher; the plain gradient was used");
  rho_ = next_;
  return report;
}

}  // namespace pois
