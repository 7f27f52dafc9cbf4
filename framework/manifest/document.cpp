#include "manifest/document.hpp"

#include <fstream>
#include <sstream>
#include <vector>

namespace pois {

namespace {

SourceLocation from_source(const toml::source_region& src, const std::string& fallback) {
  SourceLocation loc;
  loc.file = src.path ? *src.path : fallback;
  loc.line = src.begin.line;
  loc.column = src.begin.column;
  return loc;
}

std::string describe(const toml::parse_error& e) {
  return std::string(e.description());
}

}  // namespace

ManifestDocument ManifestDocument::parse_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path.string(), 0, 0}, "cannot read manifest file");
  std::ostringstream text;
  text << in.rdbuf();
  std::filesystem::path base = path.parent_path();
  if (base.empty()) base = ".";
  return parse_string(text.str(), path.string(), base);
}

ManifestDocument ManifestDocument::parse_string(std::string_view text, std::string source_name,
                                                std::filesystem::path base_directory) {
  ManifestDocument doc;
  doc.source_name_ = std::move(source_name);
  doc.base_directory_ = std::move(base_directory);
  try {
    doc.root_ = toml::parse(text, std::string_view(doc.source_name_));
  } catch (const toml::parse_error& e) {
    throw InputError(from_source(e.source(), doc.source_name_), describe(e));
  }
  return doc;
}

std::string ManifestDocument::override_path(std::string_view assignment) {
  return std::string(assignment.substr(0, assignment.find('=')));
}

void ManifestDocument::apply_override(std::string_view assignment) {
  const std::string flag = "--set " + std::string(assignment);
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError({flag, 0, 0}, "expected --set key.path=value");
  const std::string path = override_path(assignment);
  const std::string text(assignment.substr(eq + 1));

  std::vector<std::string> keys;
  std::size_t start = 0;
  while (true) {
    std::size_t dot = path.find('.', start);
    keys.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (keys.back().empty()) throw InputError({flag, 0, 0}, "empty key in \"" + path + "\"");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }

  // The value as TOML; a bare word such as a component name is taken as a string.
  toml::table parsed;
  bool bare_string = false;
  try {
    parsed = toml::parse("v = " + text, std::string_view("--set"));
  } catch (const toml::parse_error&) {
    const bool looks_structured = !text.empty() && (text.front() == '[' || text.front() == '{' ||
                                                    text.front() == '"' || text.front() == '\'');
    if (looks_structured || text.empty())
      throw InputError({flag, 0, 0}, "\"" + text + "\" is not a valid TOML value");
    bare_string = true;
  }
  if (!bare_string && parsed.size() != 1)
    throw InputError({flag, 0, 0}, "the value must be a single TOML value");

  toml::table* table = &root_;
  std::string walked;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    walked += (i ? "." : "") + keys[i];
    toml::node* child = table->get(keys[i]);
    if (!child) {
      table->insert(keys[i], toml::table{});
      child = table->get(keys[i]);
    }
    if (!child->is_table()) throw InputError({flag, 0, 0}, "\"" + walked + "\" is not a table");
    table = child->as_table();
  }
  toml::node* existing = table->get(keys.back());
  if (existing && existing->is_table())
    throw InputError({flag, 0, 0}, "\"" + path + "\" is a table; set one of its keys instead");
  // A slot switched to another component: its other keys in the file were the old one's.
  const bool slot_table =
      keys.size() == 2 && keys[0] != "run" && keys[0] != "plugins" && keys[0] != "algorithm";
  // (A value that is not a string switches nothing: resolving refuses it at its flag.)
  const bool names_a_component = bare_string || parsed.get("v")->is_string();
  if (slot_table && (keys[1] == "component" || keys[1] == "plugin") && names_a_component) {
    const auto* now = existing ? existing->as_string() : nullptr;
    const bool same =
        now && (bare_string ? now->get() == text : parsed.get("v")->as_string()->get() == now->get());
    if (!same) {
      std::vector<std::string> dropped;
      for (const auto& [key, node] : *table) {
        const std::string k(key.str());
        if (k == "plugin" || k == "component" || overrides_.count(keys[0] + "." + k)) continue;
        dropped.push_back(k);
      }
      std::string list;
      for (const auto& k : dropped) {
        table->erase(k);
        list += (list.empty() ? "" : ", ") + k;
      }
      if (!dropped.empty())
        notes_.push_back(flag + ": dropped " + list + " from [" + keys[0] +
                         "] (parameters of the component it replaces; give the new one's with --set " +
                         keys[0] + ".KEY=VALUE)");
    }
  }
  if (bare_string)
    table->insert_or_assign(keys.back(), text);
  else
    table->insert_or_assign(keys.back(), *parsed.get("v"));
  overrides_[path] = flag;
}

SourceLocation ManifestDocument::location(const toml::node& node, std::string_view path) const {
  auto it = overrides_.find(path);
  if (it != overrides_.end()) return {it->second, 0, 0};
  const auto& src = node.source();
  if (src.begin.line == 0) {
    // A table created by an override of one of its keys has no position of its own.
    for (const auto& [p, flag] : overrides_)
      if (p.size() > path.size() && p.starts_with(path) && p[path.size()] == '.') return {flag, 0, 0};
    return start();
  }
  return from_source(src, source_name_);
}

}  // namespace pois
