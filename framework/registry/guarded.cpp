#include "registry/guarded.hpp"

#include <exception>
#include <stdexcept>
#include <utility>

#include "core/errors.hpp"
#include "pois/communicator.hpp"

namespace pois {

namespace {

// A ComponentError already names its origin (a component calling back into the host and
// through another component); other exceptions are translated.
// `method` names the interface method in the message. A LaneError (pois/environment.hpp)
// says which lane of a lane step failed; the sampler turns that into an episode.
template <class F>
decltype(auto) forward_call(const std::string& origin, const char* method, F&& f) {
  try {
    return f();
  } catch (const ComponentError&) {
    throw;
  } catch (const LaneError& e) {
    throw ComponentError(origin, e.what(), method, e.lane());
  } catch (const std::exception& e) {
    throw ComponentError(origin, e.what(), method);
  } catch (...) {
    throw ComponentError(origin, "unknown exception", method);
  }
}

struct Origin {
  std::string origin;
};

class GuardedEnvironment final : public Environment, public Origin {
 public:
  GuardedEnvironment(std::shared_ptr<Component> inner, std::string origin)
      : Origin{std::move(origin)}, keep_(std::move(inner)), e_(static_cast<Environment&>(*keep_)) {}
  const Box& observation_space() const override {
    return forward_call(origin, "observation_space", [&]() -> const Box& { return e_.observation_space(); });
  }
  const Box& action_space() const override {
    return forward_call(origin, "action_space", [&]() -> const Box& { return e_.action_space(); });
  }
  std::size_t lanes() const override {
    return forward_call(origin, "lanes", [&] { return e_.lanes(); });
  }
  void reset(std::size_t lane, Rng& rng, double* observation) override {
    forward_call(origin, "reset", [&] { e_.reset(lane, rng, observation); });
  }
  void step(const double* actions, const std::uint8_t* active, Rng* rngs, double* observations,
            double* rewards, std::uint8_t* terminals) override {
    forward_call(origin, "step", [&] { e_.step(actions, active, rngs, observations, rewards, terminals); });
  }
  bool draw(std::size_t lane, Scene& scene) override {
    return forward_call(origin, "draw", [&] { return e_.draw(lane, scene); });
  }

 private:
  std::shared_ptr<Component> keep_;
  Environment& e_;
};

class GuardedActionPolicy final : public ActionPolicy, public Origin {
 public:
  GuardedActionPolicy(std::shared_ptr<Component> inner, std::string origin)
      : Origin{std::move(origin)}, keep_(std::move(inner)), p_(static_cast<ActionPolicy&>(*keep_)) {}
  std::string_view family() const override {
    return forward_call(origin, "family", [&] { return p_.family(); });
  }
  std::size_t parameter_count() const override {
    return forward_call(origin, "parameter_count", [&] { return p_.parameter_count(); });
  }
  Eigen::VectorXd initial_parameters(Rng& rng) const override {
    return forward_call(origin, "initial_parameters", [&] { return p_.initial_parameters(rng); });
  }
  void forward(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::MatrixXd>& obs,
               Eigen::Ref<Eigen::MatrixXd> dist) override {
    forward_call(origin, "forward", [&] { p_.forward(theta, obs, dist); });
  }
  void backward(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::MatrixXd>& obs,
                const Eigen::Ref<const Eigen::MatrixXd>& upstream,
                Eigen::Ref<Eigen::VectorXd> grad) override {
    forward_call(origin, "backward", [&] { p_.backward(theta, obs, upstream, grad); });
  }

 private:
  std::shared_ptr<Component> keep_;
  ActionPolicy& p_;
};

class GuardedController final : public Controller, public Origin {
 public:
  GuardedController(std::shared_ptr<Component> inner, std::string origin)
      : Origin{std::move(origin)}, keep_(std::move(inner)), c_(static_cast<Controller&>(*keep_)) {}
  std::size_t parameter_count() const override {
    return forward_call(origin, "parameter_count", [&] { return c_.parameter_count(); });
  }
  Eigen::VectorXd initial_parameters(Rng& rng) const override {
    return forward_call(origin, "initial_parameters", [&] { return c_.initial_parameters(rng); });
  }
  void act(const Eigen::Ref<const Eigen::MatrixXd>& params, const Eigen::Ref<const Eigen::MatrixXd>& obs,
           Eigen::Ref<Eigen::MatrixXd> actions) override {
    forward_call(origin, "act", [&] { c_.act(params, obs, actions); });
  }
  std::vector<std::string> groupings() const override {
    return forward_call(origin, "groupings", [&] { return c_.groupings(); });
  }
  std::vector<std::size_t> parameter_groups(std::string_view grouping) const override {
    return forward_call(origin, "parameter_groups", [&] { return c_.parameter_groups(grouping); });
  }

 private:
  std::shared_ptr<Component> keep_;
  Controller& c_;
};

class GuardedDistribution final : public ParameterDistribution, public Origin {
 public:
  using V = Eigen::Ref<const Eigen::VectorXd>;
  GuardedDistribution(std::shared_ptr<Component> inner, std::string origin)
      : Origin{std::move(origin)}, keep_(std::move(inner)), d_(static_cast<ParameterDistribution&>(*keep_)) {}
  std::string_view family() const override {
    return forward_call(origin, "family", [&] { return d_.family(); });
  }
  std::size_t dimension() const override {
    return forward_call(origin, "dimension", [&] { return d_.dimension(); });
  }
  std::size_t parameter_count() const override {
    return forward_call(origin, "parameter_count", [&] { return d_.parameter_count(); });
  }
  Eigen::VectorXd initial_parameters(const V& theta0) const override {
    return forward_call(origin, "initial_parameters", [&] { return d_.initial_parameters(theta0); });
  }
  void sample(const V& rho, Rng& rng, Eigen::Ref<Eigen::VectorXd> theta) const override {
    forward_call(origin, "sample", [&] { d_.sample(rho, rng, theta); });
  }
  void log_density(const V& rho, const Eigen::Ref<const Eigen::MatrixXd>& thetas,
                   Eigen::Ref<Eigen::VectorXd> out) const override {
    forward_call(origin, "log_density", [&] { d_.log_density(rho, thetas, out); });
  }
  void log_density_gradient(const V& rho, const Eigen::Ref<const Eigen::MatrixXd>& thetas,
                            const V& coefficients, Eigen::Ref<Eigen::VectorXd> gradient) const override {
    forward_call(origin, "log_density_gradient",
                 [&] { d_.log_density_gradient(rho, thetas, coefficients, gradient); });
  }
  bool natural_direction(const V& rho, const V& g, Eigen::Ref<Eigen::VectorXd> out) const override {
    return forward_call(origin, "natural_direction", [&] { return d_.natural_direction(rho, g, out); });
  }
  void mean(const V& rho, Eigen::Ref<Eigen::VectorXd> theta) const override {
    forward_call(origin, "mean", [&] { d_.mean(rho, theta); });
  }
  std::size_t distribution_size() const override {
    return forward_call(origin, "distribution_size", [&] { return d_.distribution_size(); });
  }
  void distribution(const V& rho, Eigen::Ref<Eigen::VectorXd> out) const override {
    forward_call(origin, "distribution", [&] { d_.distribution(rho, out); });
  }
  void distribution_backward(const V& rho, const V& upstream,
                             Eigen::Ref<Eigen::VectorXd> gradient) const override {
    forward_call(origin, "distribution_backward", [&] { d_.distribution_backward(rho, upstream, gradient); });
  }
  std::vector<std::size_t> marginal_parameters(const std::vector<std::size_t>& block) const override {
    return forward_call(origin, "marginal_parameters", [&] { return d_.marginal_parameters(block); });
  }

 private:
  std::shared_ptr<Component> keep_;
  ParameterDistribution& d_;
};

class GuardedDivergence final : public Divergence, public Origin {
 public:
  using M = Eigen::Ref<const Eigen::MatrixXd>;
  GuardedDivergence(std::shared_ptr<Component> inner, std::string origin)
      : Origin{std::move(origin)}, keep_(std::move(inner)), d_(static_cast<Divergence&>(*keep_)) {}
  std::string_view family() const override {
    return forward_call(origin, "family", [&] { return d_.family(); });
  }
  double order() const override {
    return forward_call(origin, "order", [&] { return d_.order(); });
  }
  void evaluate(const M& p, const M& q, Eigen::Ref<Eigen::VectorXd> values) const override {
    forward_call(origin, "evaluate", [&] { d_.evaluate(p, q, values); });
  }
  void evaluate_with_gradient(const M& p, const M& q, Eigen::Ref<Eigen::VectorXd> values,
                              Eigen::Ref<Eigen::MatrixXd> grad_p) const override {
    forward_call(origin, "evaluate_with_gradient", [&] { d_.evaluate_with_gradient(p, q, values, grad_p); });
  }

 private:
  std::shared_ptr<Component> keep_;
  Divergence& d_;
};

class GuardedStepRule final : public StepRule, public Origin {
 public:
  GuardedStepRule(std::shared_ptr<Component> inner, std::string origin)
      : Origin{std::move(origin)}, keep_(std::move(inner)), s_(static_cast<StepRule&>(*keep_)) {}
  void begin_phase(std::size_t dimension) override {
    forward_call(origin, "begin_phase", [&] { s_.begin_phase(dimension); });
  }
  StepResult step(Surrogate& f, const StepRequest& request) override {
    return forward_call(origin, "step", [&] { return s_.step(f, request); });
  }
  Eigen::VectorXd state() const override {
    return forward_call(origin, "state", [&] { return s_.state(); });
  }
  void restore(const Eigen::Ref<const Eigen::VectorXd>& state) override {
    forward_call(origin, "restore", [&] { s_.restore(state); });
  }

 private:
  std::shared_ptr<Component> keep_;
  StepRule& s_;
};

class GuardedOptimizer final : public Optimizer, public Origin {
 public:
  GuardedOptimizer(std::shared_ptr<Component> inner, std::string origin)
      : Origin{std::move(origin)}, keep_(std::move(inner)), o_(static_cast<Optimizer&>(*keep_)) {}
  PhaseResult optimize(Surrogate& f, const Eigen::VectorXd& x0, const PhaseLimits& limits) override {
    return forward_call(origin, "optimize", [&] { return o_.optimize(f, x0, limits); });
  }

 private:
  std::shared_ptr<Component> keep_;
  Optimizer& o_;
};

class GuardedValueFunction final : public ValueFunction, public Origin {
 public:
  GuardedValueFunction(std::shared_ptr<Component> inner, std::string origin)
      : Origin{std::move(origin)}, keep_(std::move(inner)), v_(static_cast<ValueFunction&>(*keep_)) {}
  void begin_fit(Eigen::Index columns_total, Rng& rng) override {
    forward_call(origin, "begin_fit", [&] { v_.begin_fit(columns_total, rng); });
  }
  bool next_round(FitRound& round) override {
    return forward_call(origin, "next_round", [&] { return v_.next_round(round); });
  }
  void add_partial(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                   const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                   const Eigen::Ref<const Eigen::VectorXd>& targets,
                   Eigen::Ref<Eigen::VectorXd> out) override {
    forward_call(origin, "add_partial", [&] { v_.add_partial(observations, time_steps, targets, out); });
  }
  void finish_round(const Eigen::Ref<const Eigen::VectorXd>& sum) override {
    forward_call(origin, "finish_round", [&] { v_.finish_round(sum); });
  }
  void predict(const Eigen::Ref<const Eigen::MatrixXd>& observations,
               const Eigen::Ref<const Eigen::VectorXd>& time_steps,
               Eigen::Ref<Eigen::VectorXd> values) override {
    forward_call(origin, "predict", [&] { v_.predict(observations, time_steps, values); });
  }
  Eigen::VectorXd state() const override {
    return forward_call(origin, "state", [&] { return v_.state(); });
  }
  void restore(const Eigen::Ref<const Eigen::VectorXd>& state) override {
    forward_call(origin, "restore", [&] { v_.restore(state); });
  }

 private:
  std::shared_ptr<Component> keep_;
  ValueFunction& v_;
};

// An algorithm's calls: as forward_call, but the ranks' RankFailure passes untouched (the
// run loop reports which rank failed) and an EpisodeError names its episode.
template <class F>
decltype(auto) forward_algorithm_call(const std::string& origin, const char* method, F&& f) {
  try {
    return f();
  } catch (const ComponentError&) {
    throw;
  } catch (const RankFailure&) {
    throw;
  } catch (const EpisodeError& e) {
    throw ComponentError(origin, e.what(), method, std::nullopt, "episode " + std::to_string(e.episode));
  } catch (const std::exception& e) {
    throw ComponentError(origin, e.what(), method);
  } catch (...) {
    throw ComponentError(origin, "unknown exception", method);
  }
}

class GuardedAlgorithm final : public Algorithm {
 public:
  GuardedAlgorithm(std::shared_ptr<Algorithm> inner, std::string origin)
      : origin_(std::move(origin)), keep_(std::move(inner)), a_(*keep_) {}
  Behaviour behaviour() const override {
    return forward_algorithm_call(origin_, "behaviour", [&] { return a_.behaviour(); });
  }
  const Eigen::VectorXd& parameters() const override {
    return forward_algorithm_call(origin_, "parameters",
                                  [&]() -> const Eigen::VectorXd& { return a_.parameters(); });
  }
  void set_parameters(const Eigen::VectorXd& x) override {
    forward_algorithm_call(origin_, "set_parameters", [&] { a_.set_parameters(x); });
  }
  IterationReport update(const Batch& batch) override {
    return forward_algorithm_call(origin_, "update", [&] { return a_.update(batch); });
  }
  bool antithetic_sampling() const override {
    return forward_algorithm_call(origin_, "antithetic_sampling", [&] { return a_.antithetic_sampling(); });
  }
  Eigen::VectorXd state() const override {
    return forward_algorithm_call(origin_, "state", [&] { return a_.state(); });
  }
  // restore()'s std::invalid_argument (a state of the wrong size) stays one: the run loop
  // reports it as a checkpoint that does not belong to the experiment.
  void restore(const Eigen::VectorXd& state) override {
    try {
      a_.restore(state);
    } catch (const std::invalid_argument&) {
      throw;
    } catch (const std::exception& e) {
      throw ComponentError(origin_, e.what(), "restore");
    } catch (...) {
      throw ComponentError(origin_, "unknown exception", "restore");
    }
  }
  bool distribute(Communicator* communicator) override {
    return forward_algorithm_call(origin_, "distribute", [&] { return a_.distribute(communicator); });
  }

 private:
  std::string origin_;
  std::shared_ptr<Algorithm> keep_;
  Algorithm& a_;
};

}  // namespace

std::shared_ptr<Algorithm> guard_algorithm(std::shared_ptr<Algorithm> inner, std::string origin) {
  return std::make_shared<GuardedAlgorithm>(std::move(inner), std::move(origin));
}

std::shared_ptr<Component> guard_component(Kind kind, std::shared_ptr<Component> inner, std::string origin) {
  switch (kind) {
    case Kind::environment:
      return std::make_shared<GuardedEnvironment>(std::move(inner), std::move(origin));
    case Kind::action_policy:
      return std::make_shared<GuardedActionPolicy>(std::move(inner), std::move(origin));
    case Kind::controller:
      return std::make_shared<GuardedController>(std::move(inner), std::move(origin));
    case Kind::parameter_distribution:
      return std::make_shared<GuardedDistribution>(std::move(inner), std::move(origin));
    case Kind::divergence:
      return std::make_shared<GuardedDivergence>(std::move(inner), std::move(origin));
    case Kind::step_rule:
      return std::make_shared<GuardedStepRule>(std::move(inner), std::move(origin));
    case Kind::optimizer:
      return std::make_shared<GuardedOptimizer>(std::move(inner), std::move(origin));
    case Kind::value_function:
      return std::make_shared<GuardedValueFunction>(std::move(inner), std::move(origin));
    case Kind::algorithm:
      break;  // guard_algorithm
  }
  throw std::logic_error("unknown component kind");
}

std::string component_origin(const Component& c) {
  if (auto* o = dynamic_cast<const Origin*>(&c)) return o->origin;
  return {};
}

}  // namespace pois
