// The components an algorithm gets, checked once against its slot declarations (kinds
// and families), for every algorithm alike.
#include "pois/algorithms/validate_components.hpp"

#include <string>

namespace pois {

namespace {

bool filled(const AlgorithmComponents& c, Kind kind) {
  switch (kind) {
    case Kind::action_policy:
      return c.policy != nullptr;
    case Kind::controller:
      return c.controller != nullptr;
    case Kind::parameter_distribution:
      return c.hyperpolicy != nullptr;
    case Kind::divergence:
      return c.divergence != nullptr;
    case Kind::step_rule:
      return c.step_rule != nullptr;
    case Kind::optimizer:
      return c.optimizer != nullptr;
    case Kind::value_function:
      return c.value_function != nullptr;
    case Kind::environment:
    case Kind::algorithm:
      return false;
  }
  return false;
}

// The family of the component in a slot of kind `kind`, or empty when the kind has none.
std::string family_of(const AlgorithmComponents& c, Kind kind) {
  switch (kind) {
    case Kind::action_policy:
      return std::string(c.policy->family());
    case Kind::parameter_distribution:
      return std::string(c.hyperpolicy->family());
    case Kind::divergence:
      return std::string(c.divergence->family());
    default:
      return {};
  }
}

std::string kinds_text(const std::vector<Kind>& kinds) {
  std::string s;
  for (std::size_t i = 0; i < kinds.size(); ++i)
    s += (i == 0 ? "" : i + 1 == kinds.size() ? " or " : ", ") + std::string(kind_name(kinds[i]));
  return s;
}

}  // namespace

void validate_components(const std::string& name, Behaviour behaviour, const std::vector<SlotInfo>& slots,
                         const AlgorithmComponents& c) {
  Kind behavioural = Kind::action_policy;
  if (behaviour == Behaviour::parameter_based) behavioural = Kind::parameter_distribution;
  const std::string behavioural_family = filled(c, behavioural) ? family_of(c, behavioural) : std::string();
  for (const SlotInfo& slot : slots) {
    int count = 0;
    Kind kind = slot.kinds.front();
    for (Kind k : slot.kinds)
      if (filled(c, k)) {
        ++count;
        kind = k;
      }
    if (count == 0 && slot.optional) continue;
    if (count != 1)
      throw SlotMismatch(slot.name,
                         name + " needs exactly one " + kinds_text(slot.kinds) + " in [" + slot.name + "]");
    const std::string family = family_of(c, kind);
    if (!slot.family.empty() && family != slot.family)
      throw SlotMismatch(slot.name, "family '" + family + "' is not supported by " + name + ", which needs " +
                                        slot.family + " (the host evaluates its densities)");
    if (kind == Kind::divergence && family != behavioural_family)
      throw SlotMismatch(slot.name, "is for the " + family + " family; the " +
                                        (behavioural == Kind::action_policy ? "policy" : "hyperpolicy") +
                                        " is " + behavioural_family);
  }
}

}  // namespace pois
