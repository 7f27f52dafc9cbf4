#include "manifest/resolve.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

namespace pois {

namespace fs = std::filesystem;

namespace {

const char* node_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "real";
    case toml::node_type::boolean:
      return "boolean";
    case toml::node_type::date:
      return "date";
    case toml::node_type::time:
      return "time";
    case toml::node_type::date_time:
      return "date-time";
    default:
      return "value";
  }
}

// "a real", "an integer".
std::string a_or_an(std::string_view word) {
  const bool vowel = !word.empty() && std::string_view("aeiou").find(word.front()) != std::string_view::npos;
  return std::string(vowel ? "an " : "a ") + std::string(word);
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s.empty() ? "(none)" : s;
}

// Reads the keys of `table` (except `reserved`) as the parameters `schema` declares.
Params read_params(const ManifestDocument& doc, const toml::table& table, const std::string& path,
                   const ParamSchema& schema, const std::set<std::string>& reserved, const std::string& owner,
                   const SourceLocation& table_where, KeyLocations& keys) {
  Params params = Params::defaults(schema);
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    if (reserved.count(k)) continue;
    const std::string kp = path + "." + k;
    const SourceLocation where = doc.location(node, kp);
    const ParamSpec* spec = schema.find(k);
    if (!spec) {
      // Point at the key itself, not its value.
      SourceLocation key_where = where;
      if (key.source().begin.line > 0 && where.line > 0) {
        key_where.line = key.source().begin.line;
        key_where.column = key.source().begin.column;
      }
      std::vector<std::string> known;
      for (const auto& s : schema.specs()) known.push_back(s.name);
      std::sort(known.begin(), known.end());
      throw InputError(key_where, "unknown key \"" + k + "\" in [" + path + "] (" + owner +
                                      " accepts: " + join_names(known) + ")");
    }
    ParamValue value;
    auto wrong_type = [&] {
      return InputError(where, "\"" + kp + "\" expects " + a_or_an(param_type_name(spec->type)) + ", got " +
                                   a_or_an(node_type_name(node)));
    };
    switch (spec->type) {
      case ParamType::boolean:
        if (!node.is_boolean()) throw wrong_type();
        value = node.as_boolean()->get();
        break;
      case ParamType::integer:
        if (!node.is_integer()) throw wrong_type();
        value = node.as_integer()->get();
        break;
      case ParamType::real:
        if (node.is_integer())
          value = static_cast<double>(node.as_integer()->get());
        else if (node.is_floating_point())
          value = node.as_floating_point()->get();
        else
          throw wrong_type();
        break;
      case ParamType::string:
        if (!node.is_string()) throw wrong_type();
        value = node.as_string()->get();
        break;
      case ParamType::real_list: {
        if (!node.is_array()) throw wrong_type();
        std::vector<double> list;
        for (const auto& e : *node.as_array()) {
          if (e.is_integer())
            list.push_back(static_cast<double>(e.as_integer()->get()));
          else if (e.is_floating_point())
            list.push_back(e.as_floating_point()->get());
          else
            throw InputError(
                doc.location(e, kp),
                "\"" + kp + "\" expects a list of reals, got an element of type " + node_type_name(e));
        }
        value = std::move(list);
        break;
      }
    }
    if (std::string err = spec->check(value); !err.empty()) throw InputError(where, "\"" + kp + "\" " + err);
    params.set(k, std::move(value));
    keys[k] = where;
  }
  for (const auto& s : schema.specs())
    if (!params.contains(s.name))
      throw InputError(table_where, "[" + path + "] needs \"" + s.name + "\" (" + s.description + ")");
  return params;
}

const toml::table* child_table(const ManifestDocument& doc, const std::string& name) {
  const toml::node* n = doc.root().get(name);
  if (!n) return nullptr;
  if (!n->is_table())
    throw InputError(doc.location(*n, name),
                     "\"" + name + "\" must be a table ([" + name + "]), got " + a_or_an(node_type_name(*n)));
  return n->as_table();
}

std::string string_key(const ManifestDocument& doc, const toml::table& t, const std::string& path,
                       const std::string& key, const SourceLocation& table_where, bool required) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) throw InputError(table_where, "[" + path + "] needs \"" + key + "\"");
    return {};
  }
  if (!n->is_string())
    throw InputError(doc.location(*n, path + "." + key),
                     "\"" + path + "." + key + "\" expects a string, got " + a_or_an(node_type_name(*n)));
  std::string v = n->as_string()->get();
  if (v.empty())
    throw InputError(doc.location(*n, path + "." + key), "\"" + path + "." + key + "\" is empty");
  return v;
}

// [plugins] paths = [...]: each directory as searched and as the manifest copy writes it.
struct PluginDirectory {
  fs::path searched;    // relative paths against the manifest's directory
  std::string written;  // canonical
};

std::vector<PluginDirectory> read_plugins_table(const ManifestDocument& doc) {
  std::vector<PluginDirectory> dirs;
  const toml::table* plugins = child_table(doc, "plugins");
  if (!plugins) return dirs;
  for (const auto& [key, node] : *plugins) {
    const std::string k(key.str());
    if (k != "paths")
      throw InputError(doc.location(node, "plugins." + k),
                       "unknown key \"" + k + "\" in [plugins] (it accepts: paths)");
    if (!node.is_array())
      throw InputError(
          doc.location(node, "plugins.paths"),
          "\"plugins.paths\" expects a list of directories, got a " + std::string(node_type_name(node)));
    for (const auto& e : *node.as_array()) {
      if (!e.is_string())
        throw InputError(doc.location(e, "plugins.paths"), "\"plugins.paths\" entries must be strings");
      std::string d = e.as_string()->get();
      fs::path p(d);
      if (p.is_relative()) p = doc.base_directory() / p;
      std::error_code ec;
      if (!fs::is_directory(p, ec))
        throw InputError(doc.location(e, "plugins.paths"),
                         "plugin directory " + p.string() + " does not exist");
      dirs.push_back({p, fs::weakly_canonical(p, ec).string()});
    }
  }
  return dirs;
}

std::string kinds_text(const std::vector<Kind>& kinds) {
  std::string s;
  for (std::size_t i = 0; i < kinds.size(); ++i)
    s += std::string(i ? (i + 1 == kinds.size() ? " or " : ", ") : "") + a_or_an(kind_name(kinds[i]));
  return s;
}

ComponentChoice resolve_slot(const ManifestDocument& doc, Registry& registry, const SlotInfo& slot,
                             const SourceLocation& algorithm_where, const std::string& algorithm_name) {
  ComponentChoice c;
  c.slot = slot.name;
  const toml::table* t = child_table(doc, slot.name);
  static const toml::table empty;
  if (!t && slot.default_plugin.empty())
    throw InputError(algorithm_where, algorithm_name + " needs a [" + slot.name + "] table naming " +
                                          kinds_text(slot.kinds) +
                                          " (plugin = \"...\", component = \"...\")");
  const SourceLocation where = t ? doc.location(*t, slot.name) : algorithm_where;
  c.where = where;
  const toml::table& table = t ? *t : empty;
  const bool has_plugin = table.contains("plugin"), has_component = table.contains("component");
  if (!has_plugin && !has_component && !slot.default_plugin.empty()) {
    c.plugin = slot.default_plugin;
    c.component = slot.default_component;
    c.defaulted = true;
  } else {
    c.plugin = string_key(doc, table, slot.name, "plugin", where, true);
    c.component = string_key(doc, table, slot.name, "component", where, true);
  }
  const SourceLocation plugin_where =
      has_plugin ? doc.location(*table.get("plugin"), slot.name + ".plugin") : where;
  const SourceLocation component_where =
      has_component ? doc.location(*table.get("component"), slot.name + ".component") : where;
  try {
    c.library = registry.load(c.plugin, doc.base_directory());
    // A path is written out absolute, so the run directory's manifest copy finds it too.
    if (c.plugin.find('/') != std::string::npos || c.plugin.ends_with(".so"))
      c.plugin = c.library->path().string();
  } catch (const PluginLoadError& e) {
    throw InputError(plugin_where, e.what());
  } catch (const ComponentError& e) {
    throw InputError(plugin_where, e.what());
  }
  c.info = c.library->find(c.component);
  if (!c.info) {
    std::vector<std::string> names;
    for (const auto& i : c.library->components()) names.push_back(i.name);
    throw InputError(component_where, "plugin \"" + c.plugin + "\" has no component \"" + c.component +
                                          "\" (it has: " + join_names(names) + ")");
  }
  if (std::find(slot.kinds.begin(), slot.kinds.end(), c.info->kind) == slot.kinds.end())
    throw InputError(component_where, "\"" + c.plugin + "/" + c.component + "\" is " +
                                          kinds_text({c.info->kind}) + "; [" + slot.name + "] of " +
                                          algorithm_name + " takes " + kinds_text(slot.kinds));
  c.params = read_params(doc, table, slot.name, c.info->schema, {"plugin", "component"},
                         c.plugin + "/" + c.component, where, c.keys);
  return c;
}

// [algorithm] name (and plugin): the library that registers the algorithm. Without a
// plugin key, the first library in the search order that registers the name.
void resolve_algorithm(const ManifestDocument& doc, Registry& registry, const toml::table& alg,
                       const std::string& name, ResolvedManifest& m) {
  const SourceLocation name_where = doc.location(*alg.get("name"), "algorithm.name");
  if (alg.contains("plugin")) {
    m.algorithm_plugin = string_key(doc, alg, "algorithm", "plugin", m.algorithm_where, true);
    const SourceLocation plugin_where = doc.location(*alg.get("plugin"), "algorithm.plugin");
    try {
      m.algorithm_library = registry.load(m.algorithm_plugin, doc.base_directory());
    } catch (const PluginLoadError& e) {
      throw InputError(plugin_where, e.what());
    } catch (const ComponentError& e) {
      throw InputError(plugin_where, e.what());
    }
    if (m.algorithm_plugin.find('/') != std::string::npos || m.algorithm_plugin.ends_with(".so"))
      m.algorithm_plugin = m.algorithm_library->path().string();
    m.algorithm = m.algorithm_library->find_algorithm(name);
    if (!m.algorithm) {
      std::vector<std::string> names;
      for (const auto& a : m.algorithm_library->algorithms()) names.push_back(a.name);
      throw InputError(name_where, "plugin \"" + m.algorithm_plugin + "\" has no algorithm \"" + name +
                                       "\" (it has: " + join_names(names) + ")");
    }
    return;
  }
  const std::vector<fs::path> libraries = registry.algorithm_libraries(name);
  if (libraries.empty())
    throw InputError(name_where, "unknown algorithm \"" + name +
                                     "\" (known: " + join_names(registry.algorithm_names()) +
                                     "; `pois plugins` lists them with their plugins)");
  try {
    m.algorithm_library = registry.load(libraries.front().string());
  } catch (const PluginLoadError& e) {
    throw InputError(name_where, "algorithm \"" + name + "\": " + e.what());
  } catch (const ComponentError& e) {
    throw InputError(name_where, "algorithm \"" + name + "\": " + e.what());
  }
  m.algorithm_plugin = m.algorithm_library->name();
  m.algorithm = m.algorithm_library->find_algorithm(name);
  if (!m.algorithm)  // listed in the symbol table but not registered: a damaged library
    throw InputError(name_where, libraries.front().string() + " lists algorithm \"" + name +
                                     "\" but does not register it");
  m.algorithm_shadowed.assign(libraries.begin() + 1, libraries.end());
}

}  // namespace

const SettingsSchema<RunSettings>& run_settings_schema() {
  using R = RunSettings;
  static const SettingsSchema<RunSettings> schema = [] {
    SettingsSchema<RunSettings> s;
    s.integer("seed", &R::seed, "random seed; every draw derives from (seed, iteration, episode)")
        .integer("iterations", &R::iterations, "iterations (batches) of the algorithm")
        .at_least(1)
        .results_neutral()
        .integer("episodes", &R::episodes, "episodes N per iteration (a batch must fit in memory)")
        .range(1, 1e7)
        .integer("horizon", &R::horizon, "maximum steps H per episode (a batch must fit in memory)")
        .range(1, 1e8)
        .real("gamma", &R::gamma, "discount factor of the returns the algorithm optimises")
        .range(0, 1)
        .integer("threads", &R::threads,
                 "threads for sampling and the A-POIS offline phase; 0 uses every core")
        .range(0, 1024)
        .results_neutral()
        .integer("lanes", &R::lanes,
                 "environment copies stepped together per thread (speed only; results do not depend on it)")
        .range(1, 4096)
        .results_neutral()
        .integer("checkpoint_every", &R::checkpoint_every,
                 "write a checkpoint every this many iterations (0: only at the end or on interruption)")
        .at_least(0)
        .results_neutral()
        .string("output", &R::output,
                "run directory; --out overrides it; empty: runs/<manifest name>-<date-time>")
        .results_neutral()
        .boolean("save_batches", &R::save_batches,
                 "write batches/iteration-NNNNNN.csv per iteration: each episode's return, sampled "
                 "parameters and importance weight at the accepted target")
        .results_neutral()
        .real("collapse_warning", &R::collapse_warning,
              "warn (console, events.jsonl) once every deviation of the behavioural distribution is below "
              "this: exploration has stopped (0: never)")
        .at_least(0.0)
        .results_neutral();
    return s;
  }();
  return schema;
}

const ParamSchema& run_schema() {
  return run_settings_schema().params();
}

std::vector<fs::path> plugin_directories(const ManifestDocument& doc) {
  std::vector<fs::path> dirs;
  for (const auto& d : read_plugins_table(doc)) dirs.push_back(d.searched);
  return dirs;
}

const ComponentChoice* ResolvedManifest::find(std::string_view slot) const {
  for (const auto& c : components)
    if (c.slot == slot) return &c;
  return nullptr;
}

ResolvedManifest resolve_manifest(const ManifestDocument& doc, Registry& registry) {
  ResolvedManifest m;
  m.source_name = doc.source_name();

  // [algorithm] first: it decides which other tables exist.
  const toml::table* alg = child_table(doc, "algorithm");
  if (!alg)
    throw InputError(doc.start(),
                     "missing [algorithm] table (name = \"...\"; `pois plugins` lists the algorithms)");
  m.algorithm_where = doc.location(*alg, "algorithm");
  const std::string name = string_key(doc, *alg, "algorithm", "name", m.algorithm_where, true);
  resolve_algorithm(doc, registry, *alg, name, m);
  std::set<std::string> known_tables = {"run", "plugins", "algorithm", "environment"};
  for (const auto& s : m.algorithm->slots) known_tables.insert(s.name);
  for (const auto& [key, node] : doc.root()) {
    const std::string k(key.str());
    if (!known_tables.count(k)) {
      std::vector<std::string> names(known_tables.begin(), known_tables.end());
      throw InputError(doc.location(node, k),
                       "unknown " + std::string(node.is_table() ? "table [" + k + "]" : "key \"" + k + "\"") +
                           " for " + name + " (expected: " + join_names(names) + ")");
    }
  }
  m.algorithm_settings = read_params(doc, *alg, "algorithm", m.algorithm->schema, {"name", "plugin"}, name,
                                     m.algorithm_where, m.algorithm_keys);

  // [run]
  static const toml::table empty;
  const toml::table* run = child_table(doc, "run");
  m.run_where = run ? doc.location(*run, "run") : doc.start();
  const Params rp =
      read_params(doc, run ? *run : empty, "run", run_schema(), {}, "[run]", m.run_where, m.run_keys);
  m.run = run_settings_schema().read(rp);

  for (const auto& d : read_plugins_table(doc)) m.plugin_paths.push_back(d.written);

  SlotInfo environment{"environment", {Kind::environment}, "", "", "the task"};
  m.components.push_back(resolve_slot(doc, registry, environment, m.algorithm_where, name));
  for (const auto& slot : m.algorithm->slots)
    m.components.push_back(resolve_slot(doc, registry, slot, m.algorithm_where, name));
  return m;
}

namespace {

std::string toml_string(const std::string& s) {
  std::ostringstream os;
  os << '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        os << "\\\"";
        break;
      case '\\':
        os << "\\\\";
        break;
      case '\n':
        os << "\\n";
        break;
      case '\t':
        os << "\\t";
        break;
      case '\r':
        os << "\\r";
        break;
      default:
        if (c < 0x20)
          os << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
        else
          os << c;
    }
  }
  os << '"';
  return os.str();
}

std::string toml_real(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = format_real(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string toml_value(const ParamValue& v) {
  switch (param_value_type(v)) {
    case ParamType::boolean:
      return std::get<bool>(v) ? "true" : "false";
    case ParamType::integer:
      return std::to_string(std::get<std::int64_t>(v));
    case ParamType::real:
      return toml_real(std::get<double>(v));
    case ParamType::string:
      return toml_string(std::get<std::string>(v));
    case ParamType::real_list: {
      std::string s = "[";
      const auto& l = std::get<std::vector<double>>(v);
      for (std::size_t i = 0; i < l.size(); ++i) s += (i ? ", " : "") + toml_real(l[i]);
      return s + "]";
    }
  }
  return {};
}

void write_params(std::ostringstream& os, const Params& p) {
  for (const auto& [k, v] : p.values()) os << k << " = " << toml_value(v) << "\n";
}

std::string manifest_toml(const ResolvedManifest& m, bool results_only) {
  std::ostringstream os;
  if (!results_only)
    os << "# Resolved from " << m.source_name << ": every value of the run, defaults included.\n\n";
  os << "[run]\n";
  const auto& run = run_settings_schema();
  for (const auto& field : run.fields())
    if (field.affects_results || !results_only)
      os << field.name << " = " << toml_value(field.value(m.run)) << "\n";
  if (!m.plugin_paths.empty()) {
    os << "\n[plugins]\npaths = [";
    for (std::size_t i = 0; i < m.plugin_paths.size(); ++i)
      os << (i ? ", " : "") << toml_string(m.plugin_paths[i]);
    os << "]\n";
  }
  os << "\n[algorithm]\nname = " << toml_string(m.algorithm->name) << "\n";
  // The fingerprint names the algorithm, not the library it came from: checkpoints of
  // runs made before algorithms were plugins still resume.
  if (!results_only) os << "plugin = " << toml_string(m.algorithm_plugin) << "\n";
  write_params(os, m.algorithm_settings);
  for (const auto& c : m.components) {
    os << "\n[" << c.slot << "]\n"
       << "plugin = " << toml_string(c.plugin) << "\n"
       << "component = " << toml_string(c.component) << "\n";
    write_params(os, c.params);
  }
  return os.str();
}

// `message` without a leading "<name>: " or "<name> " it may already carry.
bool names_itself(const std::string& message, const std::string& name) {
  return message.size() > name.size() && message.compare(0, name.size(), name) == 0 &&
         (message[name.size()] == ':' || message[name.size()] == ' ');
}

}  // namespace

std::string to_toml(const ResolvedManifest& m) {
  return manifest_toml(m, false);
}

std::string results_toml(const ResolvedManifest& m) {
  return manifest_toml(m, true);
}

InputError component_refusal(const ComponentChoice& choice, const std::string& message) {
  const std::string origin = choice.library->name() + "/" + choice.info->name;
  if (const auto named = ParamError::parse(message)) {
    const auto& [key, why] = *named;
    if (auto it = choice.keys.find(key); it != choice.keys.end())
      return InputError(it->second, "\"" + choice.slot + "." + key + "\" " + why + " (" + origin + ")");
    if (choice.info->schema.find(key))  // a default the component refuses in this context
      return InputError(choice.where,
                        "[" + choice.slot + "] " + origin + " refuses its default \"" + key + "\": " + why);
  }
  return InputError(choice.where, "[" + choice.slot + "] " + origin + " refused its parameters: " + message);
}

InputError algorithm_refusal(const ResolvedManifest& m, const std::string& message) {
  const std::string& name = m.algorithm->name;
  if (const auto named = ParamError::parse(message)) {
    const auto& [key, why] = *named;
    if (auto it = m.algorithm_keys.find(key); it != m.algorithm_keys.end())
      return InputError(it->second, "\"algorithm." + key + "\" " + why);
  }
  return InputError(m.algorithm_where, names_itself(message, name) ? message : name + ": " + message);
}

}  // namespace pois
