// The checks of each kind, called by check_component(). Internal to framework/conformance.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "conformance/check_options.hpp"
#include "conformance/check_result.hpp"
#include "pois/component.hpp"
#include "pois/params.hpp"
#include "registry/plugin_library.hpp"

namespace pois::conformance {

// Why `check` cannot count allocations in this host (no counter: skipped; malloc not
// interposed: failed), or nothing when it can.
inline std::optional<CheckResult> allocations_uncountable(const AllocationCounter& counter,
                                                          const std::string& check) {
  if (!counter.start || !counter.stop)
    return CheckResult{check, Outcome::skip, "no allocation counter in this host"};
  if (counter.interposed && !counter.interposed())
    return failed(check, "malloc is not interposed: allocations cannot be counted");
  return std::nullopt;
}

// Makes instances of one component with fixed parameters.
struct ComponentMaker {
  const PluginLibrary& library;
  const ComponentInfo& info;
  Params params;

  std::shared_ptr<Component> make(const Context& context) const {
    return library.create(info, params, context);
  }
  template <class T>
  std::shared_ptr<T> make_as(const Context& context) const {
    auto object = std::dynamic_pointer_cast<T>(make(context));
    if (!object)
      throw std::runtime_error("the factory of a " + std::string(kind_name(info.kind)) +
                               " made an object of another interface");
    return object;
  }
};

// The context a component of `kind` is made with: small spaces, one lane.
Context test_context(Kind kind);

// Empty when the object constructs with the parameters given; otherwise why not (the
// factory's own message, so that a ParamError naming another parameter is recognised).
using ConstructProblem = std::function<std::string(const Params&)>;

// Defaults construct; each declared range and choice list is refused just outside and
// accepted (and constructs) at its edges. `usable` is false when nothing else can run.
// `params`: the defaults with `given` over them; `name` is what --component selects;
// `given_source` says where `given` came from.
CheckResults check_construction(const std::string& name, const ParamSchema& schema, const Params& params,
                                const Params& given, const ConstructProblem& construct_problem, bool& usable,
                                const std::string& given_source = "the given --param values");
// The same for a component made in test_context() of its kind.
CheckResults check_construction(const ComponentMaker& maker, const Params& given, bool& usable);

CheckResults check_environment(const ComponentMaker& maker, const CheckOptions& options);
CheckResults check_action_policy(const ComponentMaker& maker, const CheckOptions& options);
CheckResults check_controller(const ComponentMaker& maker, const CheckOptions& options);
CheckResults check_parameter_distribution(const ComponentMaker& maker, const CheckOptions& options);
CheckResults check_divergence(const ComponentMaker& maker, const CheckOptions& options);
CheckResults check_value_function(const ComponentMaker& maker, const CheckOptions& options);
CheckResults check_step_rule(const ComponentMaker& maker, const CheckOptions& options);
CheckResults check_optimizer(const ComponentMaker& maker, const CheckOptions& options);

// Runs `body`, turning an exception into a failed check named `check`.
template <class F>
void guarded_check(CheckResults& out, const std::string& check, F&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    out.push_back(failed(check, std::string("threw: ") + e.what()));
  } catch (...) {
    out.push_back(failed(check, "threw a non-standard exception"));
  }
}

}  // namespace pois::conformance
