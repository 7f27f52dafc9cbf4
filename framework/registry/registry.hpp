// Finds plugin libraries and keeps each loaded once per run.
//
// Search order for a plugin named in a manifest: the manifest's [plugins] paths, then
// POIS_PLUGIN_PATH (colon-separated), then the installed plugin directory
// (<prefix>/lib/pois beside the running executable), then the build tree.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "registry/plugin_library.hpp"

namespace pois {

class Registry {
 public:
  // `first` are searched before the standard directories (manifest paths).
  explicit Registry(std::vector<std::filesystem::path> first = {});

  // POIS_PLUGIN_PATH, the installed directory, the build tree; existing ones only.
  static std::vector<std::filesystem::path> standard_directories();

  const std::vector<std::filesystem::path>& directories() const { return directories_; }

  // `plugin` is a name ("gaussian" -> pois-gaussian.so in the search directories) or a
  // path (contains '/' or ends in ".so"; relative paths against `base`).
  std::filesystem::path locate(const std::string& plugin, const std::filesystem::path& base = {}) const;
  std::shared_ptr<PluginLibrary> load(const std::string& plugin, const std::filesystem::path& base = {});

  // Every pois-*.so in the search directories, first occurrence of each name.
  std::vector<std::filesystem::path> discover() const;

  // A library that discover() and locate() pass over: a same-named one comes earlier in
  // the search order.
  struct Shadowed {
    std::filesystem::path library;  // not used
    std::filesystem::path used;     // the same name, earlier
  };
  std::vector<Shadowed> shadowed() const;

  // The libraries of discover() that register an algorithm named `name` ([algorithm] name
  // = ...), in search order, read from their symbol tables without loading them. The
  // first one serves a manifest that names no plugin; the others are shadowed. Unreadable
  // libraries are passed over (`pois plugins` names them).
  std::vector<std::filesystem::path> algorithm_libraries(std::string_view name) const;
  // Every algorithm name of discover()'s libraries, each once, in search order.
  std::vector<std::string> algorithm_names() const;
  // An algorithm registered by more than one library: `library`'s is not used.
  struct ShadowedAlgorithm {
    std::string name;
    std::filesystem::path library;  // not used for `name`
    std::filesystem::path used;
  };
  std::vector<ShadowedAlgorithm> shadowed_algorithms() const;

 private:
  // discover()'s libraries with the algorithms each lists, read once per registry.
  const std::vector<std::pair<std::filesystem::path, std::vector<std::string>>>& algorithm_listing() const;

  std::vector<std::filesystem::path> directories_;
  std::map<std::filesystem::path, std::shared_ptr<PluginLibrary>> loaded_;
  mutable std::optional<std::vector<std::pair<std::filesystem::path, std::vector<std::string>>>> algorithms_;
};

}  // namespace pois
