#include "registry/plugin_library.hpp"

#include <vector>  // before boost/dll under BOOST_DLL_USE_STD_FS

#include <algorithm>
#include <boost/dll/shared_library.hpp>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>

#include "core/errors.hpp"
#include "pois/plugin.hpp"
#include "pois/version.hpp"
#include "registry/elf_file.hpp"

namespace pois {

namespace {

constexpr std::string_view file_prefix = "pois-";
constexpr std::string_view file_suffix = ".so";

// An ABI tag's key=value fields; a field without '=' is kept apart as malformed.
struct TagFields {
  std::map<std::string, std::string> fields;
  std::vector<std::string> malformed;
};

TagFields split_tag(std::string_view tag) {
  TagFields out;
  std::size_t start = 0;
  while (start <= tag.size()) {
    std::size_t end = tag.find(';', start);
    if (end == std::string_view::npos) end = tag.size();
    std::string_view field = tag.substr(start, end - start);
    std::size_t eq = field.find('=');
    if (eq != std::string_view::npos)
      out.fields[std::string(field.substr(0, eq))] = std::string(field.substr(eq + 1));
    else if (!field.empty())
      out.malformed.emplace_back(field);
    start = end + 1;
  }
  return out;
}

std::string shown(std::string_view text) {
  constexpr std::size_t most = 80;
  std::string out = "\"" + std::string(text.substr(0, most)) + (text.size() > most ? "...\"" : "\"");
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return out;
}

// "sdk: plugin 2, host 3; eigen-align: plugin 32/32, host 16/16"
std::string describe_mismatch(std::string_view plugin, std::string_view host) {
  if (plugin.empty()) return "the plugin has no ABI tag";
  const TagFields p = split_tag(plugin), h = split_tag(host);
  if (p.fields.empty()) return "the plugin's ABI tag " + shown(plugin) + " has no key=value fields";
  std::vector<std::string> parts;
  for (const auto& [k, v] : h.fields) {
    auto it = p.fields.find(k);
    if (it == p.fields.end())
      parts.push_back(k + ": the plugin has none, host " + v);
    else if (it->second != v)
      parts.push_back(k + ": plugin " + (it->second.empty() ? "\"\"" : it->second) + ", host " + v);
  }
  for (const auto& [k, v] : p.fields)
    if (!h.fields.count(k))
      parts.push_back(k + ": plugin " + (v.empty() ? "\"\"" : v) + ", the host has none");
  for (const auto& m : p.malformed) parts.push_back("the plugin's field " + shown(m) + " is not key=value");
  if (parts.empty()) return "the tags differ in form: plugin " + shown(plugin) + ", host " + shown(host);
  std::string out;
  for (const auto& part : parts) out += (out.empty() ? "" : "; ") + part;
  return out;
}

// The file checked as ELF; a damaged one is refused with the reason, before anything else
// (Boost.DLL or the dynamic loader) reads it.
ElfFile read_elf(const std::filesystem::path& path) {
  if (const std::string problem = not_a_regular_file(path); !problem.empty())
    throw PluginLoadError(path, problem);
  try {
    return ElfFile::read(path);
  } catch (const ElfFileError& e) {
    throw PluginLoadError(path, std::string("unreadable: ") + e.what());
  }
}

}  // namespace

std::string component_name_from_identifier(std::string_view identifier) {
  std::string name(identifier);
  for (char& c : name)
    if (c == '_') c = '-';
  return name;
}

std::string plugin_name_from_path(const std::filesystem::path& path) {
  std::string file = path.filename().string();
  if (file.size() <= file_prefix.size() + file_suffix.size() || !file.starts_with(file_prefix) ||
      !file.ends_with(file_suffix))
    return {};
  return file.substr(file_prefix.size(), file.size() - file_prefix.size() - file_suffix.size());
}

struct PluginLibrary::Impl {
  boost::dll::shared_library library;
  std::vector<const plugin::ComponentRecord*> records;            // parallel to infos_
  std::vector<const plugin::AlgorithmRecord*> algorithm_records;  // parallel to algorithms_
};

PluginLibrary::PluginLibrary(std::unique_ptr<Impl> impl, std::filesystem::path path, std::string name)
    : impl_(std::move(impl)), path_(std::move(path)), name_(std::move(name)) {}

PluginLibrary::~PluginLibrary() = default;

static std::optional<std::pair<Kind, std::string>> parse_component_alias(std::string_view symbol) {
  // pois_component_<kind code>_<identifier>
  if (!symbol.starts_with(plugin::alias_prefix)) return std::nullopt;
  symbol.remove_prefix(std::string_view(plugin::alias_prefix).size());
  std::size_t sep = symbol.find('_');
  if (sep == 0 || sep == std::string_view::npos || sep + 1 >= symbol.size()) return std::nullopt;
  if (sep > 3) return std::nullopt;  // a kind code has few digits
  int code = 0;
  for (char c : symbol.substr(0, sep)) {
    if (c < '0' || c > '9') return std::nullopt;
    code = code * 10 + (c - '0');
  }
  if (code >= static_cast<int>(std::size(all_kinds))) return std::nullopt;
  return std::pair{static_cast<Kind>(code), component_name_from_identifier(symbol.substr(sep + 1))};
}

std::vector<std::pair<Kind, std::string>> PluginLibrary::list_without_loading(
    const std::filesystem::path& path) {
  std::vector<std::pair<Kind, std::string>> out;
  for (const auto& symbol : read_elf(path).exported_symbols(plugin::section))
    if (auto c = parse_component_alias(symbol)) out.push_back(std::move(*c));
  return out;
}

std::shared_ptr<PluginLibrary> PluginLibrary::load(const std::filesystem::path& path) {
  // The tag is looked for before the library is loaded: a foreign library runs no code
  // of ours and gets a clear message.
  const ElfFile elf = read_elf(path);
  const auto aliases = elf.exported_symbols("boostdll");
  if (std::find(aliases.begin(), aliases.end(), plugin::abi_alias) == aliases.end())
    throw PluginLoadError(path,
                          "not a pois plugin (it exports no ABI tag; build plugins with pois_add_plugin())");

  auto impl = std::make_unique<Impl>();
  try {
    impl->library.load(path, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    throw PluginLoadError(path, std::string("cannot be loaded: ") + e.what());
  }
  const std::string host_tag = abi_tag();
  const char* plugin_tag = nullptr;
  try {
    plugin_tag = impl->library.get_alias<plugin::AbiTagFunction>(plugin::abi_alias)();
  } catch (const std::exception& e) {
    throw PluginLoadError(path, std::string("cannot read the ABI tag: ") + e.what());
  }
  if (!plugin_tag || plugin_tag != host_tag)
    throw PluginLoadError(path, "ABI mismatch, rebuild the plugin against this pois (" +
                                    describe_mismatch(plugin_tag ? plugin_tag : "", host_tag) + ")");

  std::string name = plugin_name_from_path(path);
  if (name.empty()) name = path.stem().string();
  std::shared_ptr<PluginLibrary> lib(new PluginLibrary(std::move(impl), path, name));
  for (const auto& symbol : elf.exported_symbols(plugin::section)) {
    const auto listed = parse_component_alias(symbol);
    if (!listed) continue;
    if (listed->first == Kind::algorithm) {
      lib->read_algorithm_record(symbol);
      continue;
    }
    const plugin::ComponentRecord* record = nullptr;
    try {
      record = lib->impl_->library.get_alias<plugin::RecordFunction>(symbol)();
    } catch (const std::exception& e) {
      throw PluginLoadError(path, "cannot read component record " + symbol + ": " + e.what());
    }
    if (!record || !record->identifier || !record->schema || !record->create || record->kind != listed->first)
      throw PluginLoadError(path, "malformed component record " + symbol);
    ComponentInfo info;
    info.kind = record->kind;
    info.name = component_name_from_identifier(record->identifier);
    info.summary = record->summary ? record->summary : "";
    try {
      info.schema = record->schema();
    } catch (const std::exception& e) {
      throw ComponentError(name + "/" + info.name, std::string("schema() threw: ") + e.what());
    }
    lib->infos_.push_back(std::move(info));
    lib->impl_->records.push_back(record);
  }
  lib->sort_algorithms();
  return lib;
}

namespace {

// What the host needs of an algorithm's slots to build and sample its runs, or empty: slots
// of component kinds under distinct names that are not the manifest's other tables, the
// behavioural distribution's slot, and for a parameter-based algorithm the controller
// before the hyperpolicy over it.
std::string spec_problem(const AlgorithmInfo& a) {
  std::vector<std::string> names;
  int controller = -1, hyperpolicy = -1, policy = -1;
  for (std::size_t i = 0; i < a.slots.size(); ++i) {
    const SlotInfo& s = a.slots[i];
    if (s.name.empty() || s.name == "run" || s.name == "plugins" || s.name == "algorithm" ||
        s.name == "environment" || std::find(names.begin(), names.end(), s.name) != names.end())
      return "declares a slot named \"" + s.name + "\" (empty, repeated, or a table every manifest has)";
    names.push_back(s.name);
    if (s.kinds.empty()) return "declares slot [" + s.name + "] of no kind";
    for (Kind k : s.kinds) {
      if (k == Kind::environment || k == Kind::algorithm)
        return "declares slot [" + s.name + "] of kind " + std::string(kind_name(k));
      if (k == Kind::controller && controller < 0) controller = static_cast<int>(i);
      if (k == Kind::parameter_distribution && hyperpolicy < 0) hyperpolicy = static_cast<int>(i);
      if (k == Kind::action_policy && policy < 0) policy = static_cast<int>(i);
    }
  }
  if (a.behaviour == Behaviour::action_based && policy < 0)
    return "is action-based but declares no action-policy slot (the sampler acts with it)";
  if (a.behaviour == Behaviour::parameter_based &&
      (controller < 0 || hyperpolicy < 0 || hyperpolicy < controller))
    return "is parameter-based but declares no controller slot followed by a parameter-distribution slot "
           "(the sampler draws the controller's parameters from the hyperpolicy)";
  return {};
}

}  // namespace

void PluginLibrary::read_algorithm_record(const std::string& symbol) {
  const plugin::AlgorithmRecord* record = nullptr;
  try {
    record = impl_->library.get_alias<plugin::AlgorithmRecordFunction>(symbol)();
  } catch (const std::exception& e) {
    throw PluginLoadError(path_, "cannot read algorithm record " + symbol + ": " + e.what());
  }
  // The ABI field comes first in every version of the record, so it is read before
  // anything else of a record of another layout.
  if (record && record->abi != plugin::algorithm_abi)
    throw PluginLoadError(path_, "algorithm ABI mismatch, rebuild the plugin against this pois (" + symbol +
                                     ": algorithm ABI " + std::to_string(record->abi) + ", this pois " +
                                     std::to_string(plugin::algorithm_abi) + ")");
  if (!record || !record->identifier || !record->spec || !record->create)
    throw PluginLoadError(path_, "malformed algorithm record " + symbol);
  AlgorithmInfo info;
  info.name = component_name_from_identifier(record->identifier);
  info.summary = record->summary ? record->summary : "";
  try {
    AlgorithmSpec spec = record->spec();
    info.behaviour = spec.behaviour;
    info.schema = std::move(spec.settings);
    info.slots = std::move(spec.slots);
    info.columns = std::move(spec.columns);
  } catch (const std::exception& e) {
    throw ComponentError(name_ + "/" + info.name, std::string("spec() threw: ") + e.what());
  }
  if (const std::string why = spec_problem(info); !why.empty())
    throw PluginLoadError(path_, "algorithm " + info.name + ": spec() " + why);
  algorithms_.push_back(std::move(info));
  impl_->algorithm_records.push_back(record);
}

void PluginLibrary::sort_algorithms() {
  // By name: the symbol table's order is the linker's, not the author's.
  std::vector<std::size_t> order(algorithms_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return algorithms_[a].name < algorithms_[b].name; });
  std::vector<AlgorithmInfo> infos;
  std::vector<const plugin::AlgorithmRecord*> records;
  for (std::size_t i : order) {
    infos.push_back(std::move(algorithms_[i]));
    records.push_back(impl_->algorithm_records[i]);
  }
  algorithms_ = std::move(infos);
  impl_->algorithm_records = std::move(records);
}

const AlgorithmInfo* PluginLibrary::find_algorithm(std::string_view name) const {
  for (const auto& info : algorithms_)
    if (info.name == name) return &info;
  return nullptr;
}

std::shared_ptr<Algorithm> PluginLibrary::create_algorithm(const AlgorithmInfo& algorithm,
                                                           const Params& settings,
                                                           const AlgorithmComponents& components) const {
  const plugin::AlgorithmRecord* record = nullptr;
  for (std::size_t i = 0; i < algorithms_.size(); ++i)
    if (&algorithms_[i] == &algorithm) record = impl_->algorithm_records[i];
  if (!record) throw std::logic_error("algorithm " + algorithm.name + " is not from " + name_);
  Algorithm* raw = nullptr;
  try {
    raw = record->create(settings, components);
  } catch (const ComponentError&) {  // a component the constructor called: it names itself
    throw;
  } catch (const std::exception& e) {
    throw ComponentError(name_ + "/" + algorithm.name, e.what());
  } catch (...) {
    throw ComponentError(name_ + "/" + algorithm.name, "unknown exception");
  }
  if (!raw) throw ComponentError(name_ + "/" + algorithm.name, "factory returned no algorithm");
  std::shared_ptr<const PluginLibrary> keep = shared_from_this();
  return std::shared_ptr<Algorithm>(raw, [keep](Algorithm* p) { delete p; });
}

const ComponentInfo* PluginLibrary::find(std::string_view component) const {
  for (const auto& info : infos_)
    if (info.name == component) return &info;
  return nullptr;
}

std::shared_ptr<Component> PluginLibrary::create(const ComponentInfo& component, const Params& params,
                                                 const Context& context) const {
  const plugin::ComponentRecord* record = nullptr;
  for (std::size_t i = 0; i < infos_.size(); ++i)
    if (&infos_[i] == &component) record = impl_->records[i];
  if (!record) throw std::logic_error("component " + component.name + " is not from " + name_);
  Component* raw = nullptr;
  try {
    raw = record->create(params, context);
  } catch (const std::exception& e) {
    throw ComponentError(name_ + "/" + component.name, e.what());
  } catch (...) {
    throw ComponentError(name_ + "/" + component.name, "unknown exception");
  }
  if (!raw) throw ComponentError(name_ + "/" + component.name, "factory returned no object");
  // The deleter holds the library: the object's destructor runs while its code is mapped.
  std::shared_ptr<const PluginLibrary> keep = shared_from_this();
  return std::shared_ptr<Component>(raw, [keep](Component* p) { delete p; });
}

}  // namespace pois
