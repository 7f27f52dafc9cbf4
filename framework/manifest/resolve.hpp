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

#include "algorithms/algorithm.hpp"
#include "core/errors.hpp"
#include "manifest/document.hpp"
#include "pois/params.hpp"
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
  std::string output;  // run directory ("" : chosen by the app)
};

// The [run] table's declaration (shared by validation, `pois plugins --verbose` and docs).
const ParamSchema& run_schema();

// A slot filled with a component.
struct ComponentChoice {
  std::string slot;  // "environment", "policy", ...
  std::string plugin;     // as written (name or path)
  std::string component;  // manifest spelling
  std::shared_ptr<PluginLibrary> library;
  const ComponentInfo* info = nullptr;  // owned by library
  Params params;          // validated, defaults filled
  SourceLocation where;   // the slot's table
  std::map<std::string, SourceLocation, std::less<>> param_where;  // each parameter the manifest sets
  bool defaulted = false; // the manifest did not name it; the algorithm's default was used
};

struct ResolvedManifest {
  std::string source_name;
  RunSettings run;
  std::vector<std::string> plugin_paths;  // [plugins] paths as written
  const AlgorithmInfo* algorithm = nullptr;
  Params algorithm_settings;
  SourceLocation algorithm_where;
  std::vector<ComponentChoice> components;  // environment first, then the algorithm's slots

  const ComponentChoice* find(std::string_view slot) const;
};

// Throws InputError naming the file position (or the --set flag) of the first problem.
// `registry` is extended with the manifest's [plugins] paths.
ResolvedManifest resolve_manifest(const ManifestDocument& doc, std::unique_ptr<Registry>& registry);

// The fully resolved manifest as TOML: every default written out, so the run directory's
// copy reproduces the run on its own.
std::string to_toml(const ResolvedManifest& m);

}  // namespace pois
