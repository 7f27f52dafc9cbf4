#include "campaign/overrides.hpp"

#include "manifest/document.hpp"

namespace pois::campaign {

Overrides::Overrides(const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) items_.push_back({ManifestDocument::override_path(a), a});
}

bool Overrides::sets(const std::string& key) const {
  for (const auto& o : items_)
    if (o.key == key) return true;
  return false;
}

std::vector<std::string> Overrides::assignments() const {
  std::vector<std::string> out;
  for (const auto& o : items_) out.push_back(o.assignment);
  return out;
}

Overrides Overrides::with(const std::string& key, const std::string& value) const {
  Overrides o = *this;
  o.items_.push_back({key, key + "=" + value});
  return o;
}

}  // namespace pois::campaign
