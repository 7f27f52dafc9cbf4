// The outcome of one conformance check of a component.
#pragma once

#include <string>
#include <vector>

namespace pois::conformance {

enum class Outcome { pass, fail, skip };

struct CheckResult {
  std::string check;  // e.g. "same seed, same trajectory"
  Outcome outcome = Outcome::pass;
  std::string reason;  // what was compared, or why it failed / was skipped
};

using CheckResults = std::vector<CheckResult>;

inline CheckResult passed(std::string check, std::string reason) {
  return {std::move(check), Outcome::pass, std::move(reason)};
}
inline CheckResult failed(std::string check, std::string reason) {
  return {std::move(check), Outcome::fail, std::move(reason)};
}

}  // namespace pois::conformance
