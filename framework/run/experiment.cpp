#include "run/experiment.hpp"

#include <algorithm>
#include <thread>

#include "core/errors.hpp"
#include "pois/algorithms/validate_components.hpp"
#include "registry/guarded.hpp"
#include "run/batch_budget.hpp"
#include "run/progress_table.hpp"

namespace pois {

namespace {

std::size_t hardware_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n ? n : 1;
}

template <class T>
std::shared_ptr<T> as(const std::shared_ptr<Component>& c) {
  return std::static_pointer_cast<T>(c);
}

}  // namespace

std::shared_ptr<Component> Experiment::create(const ComponentChoice& choice, const Context& context) const {
  const std::string origin = choice.library->name() + "/" + choice.info->name;
  try {
    return guard_component(choice.info->kind, choice.library->create(*choice.info, choice.params, context),
                           origin);
  } catch (const ComponentError& e) {
    throw component_refusal(choice, e.message());
  }
}

Experiment::Experiment(const ResolvedManifest& manifest) : manifest_(manifest) {
  const ResolvedManifest& m = manifest_;
  const AlgorithmInfo& algorithm = *m.algorithm;
  const ComponentChoice& env_choice = *m.find("environment");

  Context env_context;
  env_context.lanes = 1;
  probe_environment_ = as<Environment>(create(env_choice, env_context));
  Context policy_context;
  policy_context.observation_space = probe_environment_->observation_space();
  policy_context.action_space = probe_environment_->action_space();
  if (policy_context.observation_space.dim() == 0 || policy_context.action_space.dim() == 0)
    throw InputError(env_choice.where, "[environment] has an empty observation or action space");

  pool_ = std::make_unique<WorkerPool>(m.run.threads > 0 ? static_cast<std::size_t>(m.run.threads)
                                                         : hardware_threads());
  AlgorithmComponents& parts = parts_;
  parts.pool = pool_.get();
  parts.gamma = m.run.gamma;
  parts.seed = m.run.seed;
  parts.episodes = static_cast<std::size_t>(m.run.episodes);

  // One component per slot the catalogue declares, in its order (a hyperpolicy is over
  // the controller of an earlier slot); the kind decides where it goes.
  const ComponentChoice* policy_choice = nullptr;
  const ComponentChoice* hyper_choice = nullptr;
  for (const SlotInfo& slot : algorithm.slots) {
    const ComponentChoice* choice = m.find(slot.name);
    if (!choice)
      throw std::logic_error("the manifest lacks the [" + slot.name + "] slot of " + algorithm.name);
    Context context = policy_context;
    const Kind kind = choice->info->kind;
    if (kind == Kind::parameter_distribution) {
      if (!parts.controller)
        throw std::logic_error(algorithm.name + " declares a hyperpolicy before a controller");
      context.parameter_dim = parts.controller->parameter_count();
    }
    std::shared_ptr<Component> component = create(*choice, context);
    // Before anything of batch size is allocated: the estimate needs the policy's size.
    if (kind == Kind::action_policy || kind == Kind::controller)
      check_batch_budget(m, policy_context, *choice, *component);
    components_.push_back(component);
    Component* c = component.get();
    switch (kind) {
      case Kind::action_policy:
        parts.policy = static_cast<ActionPolicy*>(c);
        policy_choice = choice;
        parts.make_policy = [this, choice, policy_context] {
          return as<ActionPolicy>(create(*choice, policy_context));
        };
        break;
      case Kind::controller:
        parts.controller = static_cast<Controller*>(c);
        policy_choice = choice;
        break;
      case Kind::parameter_distribution:
        parts.hyperpolicy = static_cast<ParameterDistribution*>(c);
        hyper_choice = choice;
        parts.make_hyperpolicy = [this, choice](std::size_t dim) {
          Context h;
          h.parameter_dim = dim;
          return as<ParameterDistribution>(create(*choice, h));
        };
        break;
      case Kind::divergence:
        parts.divergence = static_cast<Divergence*>(c);
        break;
      case Kind::step_rule:
        parts.step_rule = static_cast<StepRule*>(c);
        break;
      case Kind::optimizer:
        parts.optimizer = static_cast<Optimizer*>(c);
        break;
      case Kind::value_function:
        parts.value_function = static_cast<ValueFunction*>(c);
        break;
      case Kind::environment:
      case Kind::algorithm:
        throw std::logic_error(algorithm.name + " declares a slot of kind " + std::string(kind_name(kind)));
    }
  }
  try {
    validate_components(algorithm.name, algorithm.behaviour, algorithm.slots, parts);
  } catch (const SlotMismatch& e) {
    const ComponentChoice* choice = m.find(e.slot);
    throw InputError(
        choice ? choice->where : m.algorithm_where,
        "[" + e.slot + "] " + (choice ? choice->plugin + "/" + choice->component + " " : "") + e.what());
  }

  Rng init_rng = Rng::derive(m.run.seed, 0, 0, Rng::initialization);
  std::size_t controller_parameters = 0;
  if (algorithm.behaviour == Behaviour::action_based) {
    parts.initial_parameters = parts.policy->initial_parameters(init_rng);
    if (static_cast<std::size_t>(parts.initial_parameters.size()) != parts.policy->parameter_count())
      throw ComponentError(component_origin(*parts.policy), "initial_parameters() has the wrong size");
  } else {
    Controller* controller = parts.controller;
    ParameterDistribution* hyper = parts.hyperpolicy;
    controller_parameters = controller->parameter_count();
    const Eigen::VectorXd theta0 = controller->initial_parameters(init_rng);
    if (static_cast<std::size_t>(theta0.size()) != controller_parameters)
      throw ComponentError(component_origin(*controller), "initial_parameters() has the wrong size");
    if (hyper->dimension() != controller_parameters)
      throw InputError(hyper_choice->where, "[hyperpolicy] samples " + std::to_string(hyper->dimension()) +
                                                " parameters; the controller has " +
                                                std::to_string(controller_parameters));
    parts.initial_parameters = hyper->initial_parameters(theta0);
  }

  const std::string origin = m.algorithm_library->name() + "/" + algorithm.name;
  if (const std::string why = check_extra_columns(algorithm.columns); !why.empty())
    throw ComponentError(origin, "spec() declares a bad progress.csv column: " + why);
  try {
    algorithm_ = guard_algorithm(
        m.algorithm_library->create_algorithm(algorithm, m.algorithm_settings, parts), origin);
  } catch (const ComponentError& e) {
    if (e.origin() != origin) throw;  // one of its components failed, not the algorithm
    throw algorithm_refusal(m, e.message());
  }

  SamplerSettings s;
  s.seed = m.run.seed;
  s.episodes = static_cast<std::size_t>(m.run.episodes);
  s.horizon = static_cast<std::size_t>(m.run.horizon);
  s.gamma = m.run.gamma;
  s.lanes = static_cast<std::size_t>(m.run.lanes);
  s.record_steps = algorithm.behaviour == Behaviour::action_based;
  s.antithetic = algorithm_->antithetic_sampling();
  const std::size_t action_dim = policy_context.action_space.dim();
  auto make_environment = [this, &env_choice](std::size_t lanes) {
    Context c;
    c.lanes = lanes;
    return as<Environment>(create(env_choice, c));
  };
  auto make_actor = [&, action_dim, controller_parameters](std::size_t lanes) -> std::unique_ptr<Actor> {
    if (algorithm.behaviour == Behaviour::action_based)
      return std::make_unique<ActionPolicyActor>(as<ActionPolicy>(create(*policy_choice, policy_context)),
                                                 action_dim, lanes);
    Context hyper_context;
    hyper_context.parameter_dim = controller_parameters;
    return std::make_unique<ControllerActor>(as<Controller>(create(*policy_choice, policy_context)),
                                             as<ParameterDistribution>(create(*hyper_choice, hyper_context)),
                                             lanes);
  };
  sampler_ = std::make_unique<Sampler>(s, make_environment, make_actor, *pool_);

  const bool action_based = algorithm.behaviour == Behaviour::action_based;
  reports_deviations_ =
      (action_based ? parts.policy->family() : parts.hyperpolicy->family()) == diagonal_gaussian;
  if (reports_deviations_) {
    const std::string of = action_based
                               ? "the policy's deviations (per action, at the first state of episode 0)"
                               : "the hyperpolicy's deviations (per controller parameter)";
    progress_columns_ = {{"sigma_min", "smallest of " + of},
                         {"sigma_median", "median of " + of},
                         {"sigma_max", "largest of " + of}};
    if (action_based) deviation_policy_ = as<ActionPolicy>(create(*policy_choice, policy_context));
  }
  progress_columns_.insert(progress_columns_.end(), algorithm.columns.begin(), algorithm.columns.end());
}

std::vector<double> Experiment::deviations(const Eigen::VectorXd& parameters, const Batch& batch) {
  if (!reports_deviations_) return {};
  Eigen::VectorXd sigma;
  if (deviation_policy_) {
    if (batch.timesteps() == 0) return {};
    const Eigen::Index a = batch.actions.rows();
    deviation_state_ = batch.observations.col(0);
    deviation_distribution_.resize(2 * a, 1);
    deviation_policy_->forward(parameters, deviation_state_, deviation_distribution_);
    sigma = deviation_distribution_.col(0).tail(a).array().exp();
  } else {
    Eigen::VectorXd dist(static_cast<Eigen::Index>(parts_.hyperpolicy->distribution_size()));
    parts_.hyperpolicy->distribution(parameters, dist);
    sigma = dist.tail(dist.size() / 2).array().exp();
  }
  if (sigma.size() == 0) return {};
  std::vector<double> sorted(sigma.data(), sigma.data() + sigma.size());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  return {sorted.front(), median, sorted.back()};
}

Experiment::~Experiment() {
  // The sampler's objects go first; then the algorithm, which refers to the components
  // and the pool; the pool's threads last.
  sampler_.reset();
  algorithm_.reset();
  pool_.reset();
}

ActionPolicy* Experiment::action_policy() {
  return parts_.policy;
}

Controller* Experiment::controller() {
  return parts_.controller;
}

ParameterDistribution* Experiment::hyperpolicy() {
  return parts_.hyperpolicy;
}

std::string Experiment::description() const {
  const auto* env = manifest_.find("environment");
  const auto* policy = manifest_.find("policy");  // an algorithm of a plugin may have no such slot
  std::string text = manifest_.algorithm->name + " on " + env->library->name() + "/" + env->component;
  if (policy) text += " with " + policy->library->name() + "/" + policy->component;
  return text;
}

}  // namespace pois
