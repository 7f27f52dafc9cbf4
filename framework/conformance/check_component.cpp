#include "conformance/check_component.hpp"

#include "conformance/checks.hpp"

namespace pois::conformance {

Context test_context(Kind kind) {
  Context c;
  switch (kind) {
    case Kind::action_policy:
    case Kind::controller:
    case Kind::value_function:
      c.observation_space = Box::symmetric(3, 2.0);
      c.action_space = Box::symmetric(2, 1.0);
      break;
    case Kind::parameter_distribution:
      c.parameter_dim = 5;
      break;
    default:
      break;
  }
  return c;
}

CheckResults check_component(const PluginLibrary& library, const ComponentInfo& component,
                             const Params& given, const CheckOptions& options) {
  Params params = Params::defaults(component.schema);
  for (const auto& [name, value] : given.values()) params.set(name, value);
  const ComponentMaker maker{library, component, params};

  bool usable = false;
  CheckResults results = check_construction(maker, given, usable);
  if (!usable) return results;
  CheckResults more;
  switch (component.kind) {
    case Kind::environment:
      more = check_environment(maker, options);
      break;
    case Kind::action_policy:
      more = check_action_policy(maker, options);
      break;
    case Kind::controller:
      more = check_controller(maker, options);
      break;
    case Kind::parameter_distribution:
      more = check_parameter_distribution(maker, options);
      break;
    case Kind::divergence:
      more = check_divergence(maker, options);
      break;
    case Kind::value_function:
      more = check_value_function(maker, options);
      break;
    case Kind::step_rule:
      more = check_step_rule(maker, options);
      break;
    case Kind::optimizer:
      more = check_optimizer(maker, options);
      break;
    case Kind::algorithm:
      break;  // algorithms are not components: check_algorithm
  }
  results.insert(results.end(), more.begin(), more.end());
  return results;
}

}  // namespace pois::conformance
