// The semantic half of the manifest: every table, key, type and range checked against
// the run schema, the algorithm's schema and slots, and each component's declared
// parameters, with plugin libraries loaded (ABI checked) to read those declarations.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "manifest/document.hpp"
#include "pois/algorithm.hpp"
#include "pois/params.hpp"
#include "pois/settings.hpp"
#include "registry/plugin_library.hpp"
#include "registry/registry.hpp"

namespace pois {

struct RunSettings {
  std::uint64_t seed = 1;
  std::int64_t iterations = 50;
  std::int64_t episodes = 100;
  std::int64_t horizon = 500;
  double gamma = 1.0;
  std::int64_t threads = 0;  // 0: all cores
  std::int64_t lanes = 16;
  std::int64_t checkpoint_every = 10;  // iterations between checkpoints; 0: only final/interrupted
  std::string output;                  // run directory ("" : chosen by the app)
  bool save_batches = false;           // batches/iteration-<k>.csv per iteration (run/batch_file.hpp)
  double collapse_warning = 1e-6;      // warn once when every behavioural deviation is below this
};

// The [run] table, each key bound to its RunSettings field: validation, defaults, the
// manifest copy, `pois plugins --verbose`, docs and the settings a resume may change.
const SettingsSchema<RunSettings>& run_settings_schema();
// Its declared parameters.
const ParamSchema& run_schema();

// Where each key of a table was given: "name" -> FILE:LINE:COL of its value (or the
// --set flag). Keys left to their defaults are absent.
using KeyLocations = std::map<std::string, SourceLocation, std::less<>>;

// A slot filled with a component.
struct ComponentChoice {
  std::string slot;       // "environment", "policy", ...
  std::string plugin;     // as written (name or path)
  std::string component;  // manifest spelling
  std::shared_ptr<PluginLibrary> library;
  const ComponentInfo* info = nullptr;  // owned by library
  Params params;                        // validated, defaults filled
  SourceLocation where;                 // the slot's table
  KeyLocations keys;                    // where each parameter given was written
  bool defaulted = false;               // the manifest did not name it; the algorithm's default was used
};

struct ResolvedManifest {
  std::string source_name;
  RunSettings run;
  std::vector<std::string> plugin_paths;     // [plugins] paths as written
  const AlgorithmInfo* algorithm = nullptr;  // owned by algorithm_library
  std::shared_ptr<PluginLibrary> algorithm_library;
  // [algorithm] plugin as the manifest copy writes it: as written, or the library that
  // registers `name` first in the search order when the manifest names none.
  std::string algorithm_plugin;
  // Libraries that register the same algorithm name later in the search order (unused).
  std::vector<std::filesystem::path> algorithm_shadowed;
  Params algorithm_settings;
  SourceLocation algorithm_where;
  KeyLocations algorithm_keys;
  SourceLocation run_where;  // the [run] table (or the document start)
  KeyLocations run_keys;
  std::vector<ComponentChoice> components;  // environment first, then the algorithm's slots

  const ComponentChoice* find(std::string_view slot) const;
};

// The manifest's [plugins] paths (relative ones against its directory), to be searched
// before the standard directories: build the Registry from them. Throws InputError.
std::vector<std::filesystem::path> plugin_directories(const ManifestDocument& doc);

// Throws InputError naming the file position (or the --set flag) of the first problem.
// `registry` should search plugin_directories(doc) first; it loads the libraries named.
ResolvedManifest resolve_manifest(const ManifestDocument& doc, Registry& registry);

// The fully resolved manifest as TOML: every default written out, so the run directory's
// copy reproduces the run on its own.
std::string to_toml(const ResolvedManifest& m);
// The same without what does not change a run's numbers (the source name and the
// results-neutral [run] settings): equal texts, equal results. For the run fingerprint.
std::string results_toml(const ResolvedManifest& m);

// A component's factory refused `message` (a ComponentError's message): the InputError
// points at the parameter a ParamError names, else at the slot's table.
InputError component_refusal(const ComponentChoice& choice, const std::string& message);
// The algorithm refused its settings or components: at the [algorithm] key a ParamError
// names, else at the table; the message is prefixed with the algorithm's name once.
InputError algorithm_refusal(const ResolvedManifest& m, const std::string& message);

}  // namespace pois
