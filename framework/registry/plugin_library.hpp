// One loaded plugin library: its ABI tag checked, its component records read. Objects it
// creates hold the library, so no object made by a plugin outlives its code.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pois/algorithm.hpp"
#include "pois/component.hpp"
#include "pois/params.hpp"

namespace pois {

// A library that cannot be used: missing, unreadable, not a pois plugin, ABI mismatch, bad
// records. problem() is the message without the file ("unreadable: ...").
class PluginLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  PluginLoadError(const std::filesystem::path& file, const std::string& problem)
      : std::runtime_error(file.string() + ": " + problem), problem_(problem) {}
  std::string problem() const { return problem_.empty() ? what() : problem_; }

 private:
  std::string problem_;
};

struct ComponentInfo {
  Kind kind;
  std::string name;  // manifest spelling: "linear-controller"
  std::string summary;
  ParamSchema schema;
};

// An algorithm a library registers, with what its spec() declared.
struct AlgorithmInfo {
  std::string name;  // manifest [algorithm] name: "p-pois"
  std::string summary;
  Behaviour behaviour = Behaviour::action_based;
  ParamSchema schema;                 // the [algorithm] table's keys besides name and plugin
  std::vector<SlotInfo> slots;        // besides [environment]
  std::vector<ReportColumn> columns;  // progress.csv columns of its own
};

// Component names as manifests spell them: the registration identifier with '_' as '-'.
std::string component_name_from_identifier(std::string_view identifier);

class PluginLibrary : public std::enable_shared_from_this<PluginLibrary> {
 public:
  // Checks the file's ELF headers, finds the ABI-tag alias without loading, then loads
  // `path` (RTLD_NOW | RTLD_LOCAL), checks the ABI tag before calling anything else of the
  // library, and reads its component records.
  static std::shared_ptr<PluginLibrary> load(const std::filesystem::path& path);
  // The components a library registers, read from its checked symbol table without
  // loading it.
  static std::vector<std::pair<Kind, std::string>> list_without_loading(const std::filesystem::path& path);

  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  // "gaussian" for pois-gaussian.so.
  const std::string& name() const { return name_; }
  const std::filesystem::path& path() const { return path_; }
  // Components (the slot kinds) and algorithms, each in the library's registration order.
  const std::vector<ComponentInfo>& components() const { return infos_; }
  const ComponentInfo* find(std::string_view component) const;
  const std::vector<AlgorithmInfo>& algorithms() const { return algorithms_; }
  const AlgorithmInfo* find_algorithm(std::string_view name) const;

  // Calls the component's factory. The returned object keeps this library loaded.
  // Exceptions from the factory become ComponentError("plugin/component", what).
  std::shared_ptr<Component> create(const ComponentInfo& component, const Params& params,
                                    const Context& context) const;
  // Calls the algorithm's factory; the same guarantees and errors as create(). The
  // returned algorithm is not guarded (registry/guarded.hpp).
  std::shared_ptr<Algorithm> create_algorithm(const AlgorithmInfo& algorithm, const Params& settings,
                                              const AlgorithmComponents& components) const;

 private:
  struct Impl;
  PluginLibrary(std::unique_ptr<Impl> impl, std::filesystem::path path, std::string name);
  void read_algorithm_record(const std::string& symbol);
  void sort_algorithms();
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
  std::string name_;
  std::vector<ComponentInfo> infos_;
  std::vector<AlgorithmInfo> algorithms_;
};

// The plugin name of a library file: "pois-gaussian.so" -> "gaussian"; empty if the file
// does not follow the naming.
std::string plugin_name_from_path(const std::filesystem::path& path);

}  // namespace pois
