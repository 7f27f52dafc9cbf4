#include "run/experiment.hpp"

#include <thread>

#include "core/errors.hpp"
#include "registry/guarded.hpp"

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
    const std::string message = std::string(e.what()).substr(std::string("component " + origin + ": ").size());
    // A refusal of one parameter's value points at that key when the manifest sets it.
    if (const auto it = choice.param_where.find(e.parameter()); !e.parameter().empty() && it != choice.param_where.end())
      throw InputError(it->second, "\"" + choice.slot + "." + e.parameter() + "\" refused by " + origin + ": " + message);
    throw InputError(choice.where, "[" + choice.slot + "] " + origin + " refused its parameters: " + message);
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

  const ComponentChoice* policy_choice = m.find("policy");
  const ComponentChoice* hyper_choice = m.find("hyperpolicy");
  const ComponentChoice* divergence_choice = m.find("divergence");
  const ComponentChoice* step_choice = m.find("step");
  if (!policy_choice || !divergence_choice || !step_choice)
    throw std::logic_error("algorithm " + algorithm.name + " lacks a standard slot");

  AlgorithmComponents parts;
  pool_ = std::make_unique<WorkerPool>(m.run.threads > 0 ? static_cast<std::size_t>(m.run.threads)
                                                         : hardware_threads());
  parts.pool = pool_.get();
  Rng init_rng = Rng::derive(m.run.seed, 0, 0, Rng::initialization);
  policy_ = create(*policy_choice, policy_context);
  divergence_ = create(*divergence_choice, Context{});
  auto* divergence = static_cast<Divergence*>(divergence_.get());
  parts.divergence = divergence;
  step_ = create(*step_choice, Context{});
  if (step_choice->info->kind == Kind::step_rule)
    parts.step_rule = static_cast<StepRule*>(step_.get());
  else
    parts.optimizer = static_cast<Optimizer*>(step_.get());

  std::string family;
  std::size_t controller_parameters = 0;
  if (algorithm.behaviour == Behaviour::action_based) {
    auto* policy = static_cast<ActionPolicy*>(policy_.get());
    parts.policy = policy;
    parts.make_policy = [this, policy_choice, policy_context] {
      return as<ActionPolicy>(create(*policy_choice, policy_context));
    };
    parts.initial_parameters = policy->initial_parameters(init_rng);
    if (static_cast<std::size_t>(parts.initial_parameters.size()) != policy->parameter_count())
      throw ComponentError(component_origin(*policy), "initial_parameters() has the wrong size");
    family = std::string(policy->family());
  } else {
    if (!hyper_choice) throw std::logic_error("parameter-based algorithm without a hyperpolicy slot");
    auto* controller = static_cast<Controller*>(policy_.get());
    controller_parameters = controller->parameter_count();
    Context hyper_context;
    hyper_context.parameter_dim = controller_parameters;
    hyperpolicy_ = create(*hyper_choice, hyper_context);
    auto* hyper = static_cast<ParameterDistribution*>(hyperpolicy_.get());
    parts.hyperpolicy = hyper;
    const Eigen::VectorXd theta0 = controller->initial_parameters(init_rng);
    if (static_cast<std::size_t>(theta0.size()) != controller_parameters)
      throw ComponentError(component_origin(*controller), "initial_parameters() has the wrong size");
    if (hyper->dimension() != controller_parameters)
      throw InputError(hyper_choice->where, "[hyperpolicy] samples " + std::to_string(hyper->dimension()) +
                                                " parameters; the controller has " +
                                                std::to_string(controller_parameters));
    parts.initial_parameters = hyper->initial_parameters(theta0);
    parts.controller = controller;
    parts.make_hyperpolicy = [this, hyper_choice](std::size_t dim) {
      Context c;
      c.parameter_dim = dim;
      return as<ParameterDistribution>(create(*hyper_choice, c));
    };
    family = std::string(hyper->family());
  }
  if (divergence->family() != family)
    throw InputError(divergence_choice->where,
                     "[divergence] " + divergence_choice->plugin + "/" + divergence_choice->component +
                         " is for the " + std::string(divergence->family()) + " family; the " +
                         (algorithm.behaviour == Behaviour::action_based ? "policy" : "hyperpolicy") +
                         " is " + family);

  try {
    algorithm_ = algorithm.create(m.algorithm_settings, parts, static_cast<std::size_t>(m.run.episodes));
  } catch (const std::invalid_argument& e) {
    throw InputError(m.algorithm_where, algorithm.name + ": " + e.what());
  }

  SamplerSettings s;
  s.seed = m.run.seed;
  s.episodes = static_cast<std::size_t>(m.run.episodes);
  s.horizon = static_cast<std::size_t>(m.run.horizon);
  s.gamma = m.run.gamma;
  s.lanes = static_cast<std::size_t>(m.run.lanes);
  s.record_steps = algorithm.behaviour == Behaviour::action_based;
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
}

Experiment::~Experiment() {
  // The sampler's objects go first; then the algorithm, which refers to the components
  // and the pool; the pool's threads last.
  sampler_.reset();
  algorithm_.reset();
  pool_.reset();
}

ActionPolicy* Experiment::action_policy() {
  return algorithm_->behaviour() == Behaviour::action_based ? static_cast<ActionPolicy*>(policy_.get())
                                                            : nullptr;
}

Controller* Experiment::controller() {
  return algorithm_->behaviour() == Behaviour::parameter_based ? static_cast<Controller*>(policy_.get())
                                                               : nullptr;
}

ParameterDistribution* Experiment::hyperpolicy() {
  return static_cast<ParameterDistribution*>(hyperpolicy_.get());
}

std::string Experiment::description() const {
  const auto* env = manifest_.find("environment");
  const auto* policy = manifest_.find("policy");
  return manifest_.algorithm->name + " on " + env->library->name() + "/" + env->component + " with " +
         policy->library->name() + "/" + policy->component;
}

}  // namespace pois
