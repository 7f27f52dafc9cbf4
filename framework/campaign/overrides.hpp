// A campaign's --set overrides, read once into key and assignment (as
// ManifestDocument::apply_override reads them), so that what a run gets and what the
// campaign itself sets (run.seed, run.iterations, run.threads) are decided by key, not
// by matching text again and again.
#pragma once

#include <string>
#include <vector>

namespace pois::campaign {

struct Override {
  std::string key;         // "run.threads"
  std::string assignment;  // "run.threads=2", as given
};

class Overrides {
 public:
  Overrides() = default;
  explicit Overrides(const std::vector<std::string>& assignments);

  const std::vector<Override>& items() const { return items_; }
  bool sets(const std::string& key) const;
  // The assignments in order, for a command line or ManifestDocument::apply_override.
  std::vector<std::string> assignments() const;
  // These, then `key=value` (which wins, coming last).
  Overrides with(const std::string& key, const std::string& value) const;

 private:
  std::vector<Override> items_;
};

}  // namespace pois::campaign
