// Registration of components and algorithms. One macro per component, at namespace scope
// of any translation unit of the plugin library:
//
//   POIS_ENVIRONMENT(cartpole, CartPole, "Cart-pole balancing (Box2D)")
//   POIS_CONTROLLER(linear_controller, LinearController, "a = W s + b")
//   POIS_ALGORITHM(cross_entropy, CrossEntropy, "Cross-entropy method over a hyperpolicy")
//
// The first argument is the component's name with '-' written as '_' (manifests say
// "linear-controller"). The type provides `static pois::ParamSchema schema()` and a
// constructor `(const pois::Params&, const pois::Context&)`; environments may instead be
// a plain Task (see environment.hpp), constructed from `const pois::Params&`. An
// algorithm (algorithm.hpp) provides `static pois::AlgorithmSpec spec()` and a
// constructor `(const pois::Params& settings, const pois::AlgorithmComponents&)`.
//
// Each registration exports one alias in the "pois" section, so the host lists a
// library's components without running any of its code. pois_add_plugin() adds the
// library's ABI tag.
#pragma once

#include <string>
#include <string_view>
#include <type_traits>
#include <vector>  // boost/dll/alias.hpp under BOOST_DLL_USE_STD_FS needs it first

#include <boost/dll/alias.hpp>

#include "pois/algorithm.hpp"
#include "pois/component.hpp"
#include "pois/distribution.hpp"
#include "pois/divergence.hpp"
#include "pois/environment.hpp"
#include "pois/optimization.hpp"
#include "pois/params.hpp"
#include "pois/policy.hpp"
#include "pois/value_function.hpp"
#include "pois/version.hpp"

namespace pois::plugin {

// The record behind each exported alias. Plain function pointers: the host calls them
// while it holds the library, and wraps what `create` returns in an owning handle.
struct ComponentRecord {
  Kind kind;
  const char* identifier;  // the macro's first argument
  const char* summary;
  ParamSchema (*schema)();
  Component* (*create)(const Params&, const Context&);
};

using RecordFunction = const ComponentRecord*();

// Bumped whenever pois/algorithm.hpp's interfaces or structs, or this record, change: the
// algorithm kind's own ABI, checked for each algorithm record on top of the library's tag.
inline constexpr int algorithm_abi = 1;

// The record of an algorithm (kind code 8).
struct AlgorithmRecord {
  int abi;  // algorithm_abi as the plugin was built
  const char* identifier;
  const char* summary;
  AlgorithmSpec (*spec)();
  Algorithm* (*create)(const Params& settings, const AlgorithmComponents& components);
};

using AlgorithmRecordFunction = const AlgorithmRecord*();
using AbiTagFunction = const char*();

inline constexpr const char* section = "pois";
inline constexpr const char* alias_prefix = "pois_component_";
inline constexpr const char* abi_alias = "pois_abi_tag";

// The exported alias of a component: pois_component_<kind code>_<identifier>.
inline std::string alias_name(Kind kind, std::string_view identifier) {
  return std::string(alias_prefix) + std::to_string(static_cast<int>(kind)) + "_" + std::string(identifier);
}

template <class T>
Component* create(const Params& params, const Context& context) {
  if constexpr (Task<T>)
    return new TaskEnvironment<T>(params, context);
  else
    return new T(params, context);
}

template <class T>
ParamSchema schema() {
  return T::schema();
}

template <class T>
Algorithm* create_algorithm(const Params& settings, const AlgorithmComponents& components) {
  return new T(settings, components);
}

template <class T>
AlgorithmSpec algorithm_spec() {
  return T::spec();
}

static_assert(static_cast<int>(Kind::environment) == 0 && static_cast<int>(Kind::action_policy) == 1 &&
                  static_cast<int>(Kind::controller) == 2 &&
                  static_cast<int>(Kind::parameter_distribution) == 3 &&
                  static_cast<int>(Kind::divergence) == 4 && static_cast<int>(Kind::step_rule) == 5 &&
                  static_cast<int>(Kind::optimizer) == 6 && static_cast<int>(Kind::value_function) == 7 &&
                  static_cast<int>(Kind::algorithm) == 8,
              "registration macros encode these kind codes");

template <Kind K, class T>
constexpr void check_kind() {
  if constexpr (K == Kind::environment)
    static_assert(Task<T> || std::is_base_of_v<Environment, T>,
                  "an environment must be a Task or derive from pois::Environment");
  else if constexpr (K == Kind::action_policy)
    static_assert(std::is_base_of_v<ActionPolicy, T>, "must derive from pois::ActionPolicy");
  else if constexpr (K == Kind::controller)
    static_assert(std::is_base_of_v<Controller, T>, "must derive from pois::Controller");
  else if constexpr (K == Kind::parameter_distribution)
    static_assert(std::is_base_of_v<ParameterDistribution, T>,
                  "must derive from pois::ParameterDistribution");
  else if constexpr (K == Kind::divergence)
    static_assert(std::is_base_of_v<Divergence, T>, "must derive from pois::Divergence");
  else if constexpr (K == Kind::step_rule)
    static_assert(std::is_base_of_v<StepRule, T>, "must derive from pois::StepRule");
  else if constexpr (K == Kind::optimizer)
    static_assert(std::is_base_of_v<Optimizer, T>, "must derive from pois::Optimizer");
  else if constexpr (K == Kind::value_function)
    static_assert(std::is_base_of_v<ValueFunction, T>, "must derive from pois::ValueFunction");
}

}  // namespace pois::plugin

// KINDCODE is the numeric value of pois::Kind; it is part of the alias name so that
// listing a library tells each component's kind without loading it.
#define POIS_REGISTER_COMPONENT(KINDCODE, IDENT, TYPE, SUMMARY)                               \
  namespace {                                                                                 \
  const ::pois::plugin::ComponentRecord* pois_record_##IDENT() {                              \
    constexpr ::pois::Kind kind = static_cast<::pois::Kind>(KINDCODE);                        \
    ::pois::plugin::check_kind<kind, TYPE>();                                                 \
    static const ::pois::plugin::ComponentRecord record{                                      \
        kind, #IDENT, SUMMARY, &::pois::plugin::schema<TYPE>, &::pois::plugin::create<TYPE>}; \
    return &record;                                                                           \
  }                                                                                           \
  }                                                                                           \
  BOOST_DLL_ALIAS_SECTIONED(pois_record_##IDENT, pois_component_##KINDCODE##_##IDENT, pois)

#define POIS_ENVIRONMENT(IDENT, TYPE, SUMMARY) POIS_REGISTER_COMPONENT(0, IDENT, TYPE, SUMMARY)
#define POIS_ACTION_POLICY(IDENT, TYPE, SUMMARY) POIS_REGISTER_COMPONENT(1, IDENT, TYPE, SUMMARY)
#define POIS_CONTROLLER(IDENT, TYPE, SUMMARY) POIS_REGISTER_COMPONENT(2, IDENT, TYPE, SUMMARY)
#define POIS_PARAMETER_DISTRIBUTION(IDENT, TYPE, SUMMARY) POIS_REGISTER_COMPONENT(3, IDENT, TYPE, SUMMARY)
#define POIS_DIVERGENCE(IDENT, TYPE, SUMMARY) POIS_REGISTER_COMPONENT(4, IDENT, TYPE, SUMMARY)
#define POIS_STEP_RULE(IDENT, TYPE, SUMMARY) POIS_REGISTER_COMPONENT(5, IDENT, TYPE, SUMMARY)
#define POIS_OPTIMIZER(IDENT, TYPE, SUMMARY) POIS_REGISTER_COMPONENT(6, IDENT, TYPE, SUMMARY)
#define POIS_VALUE_FUNCTION(IDENT, TYPE, SUMMARY) POIS_REGISTER_COMPONENT(7, IDENT, TYPE, SUMMARY)

#define POIS_ALGORITHM(IDENT, TYPE, SUMMARY)                                                            \
  namespace {                                                                                           \
  const ::pois::plugin::AlgorithmRecord* pois_record_##IDENT() {                                        \
    static_assert(std::is_base_of_v<::pois::Algorithm, TYPE>, "must derive from pois::Algorithm");      \
    static const ::pois::plugin::AlgorithmRecord record{::pois::plugin::algorithm_abi, #IDENT, SUMMARY, \
                                                        &::pois::plugin::algorithm_spec<TYPE>,          \
                                                        &::pois::plugin::create_algorithm<TYPE>};       \
    return &record;                                                                                     \
  }                                                                                                     \
  }                                                                                                     \
  BOOST_DLL_ALIAS_SECTIONED(pois_record_##IDENT, pois_component_8_##IDENT, pois)
