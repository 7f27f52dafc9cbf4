#include "registry/registry.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <set>
#include <sstream>

#include "registry/elf_file.hpp"

#ifndef POIS_BUILD_PLUGIN_DIR
#define POIS_BUILD_PLUGIN_DIR ""
#endif
#ifndef POIS_BUILD_BIN_DIR
#define POIS_BUILD_BIN_DIR ""
#endif
#ifndef POIS_PLUGIN_INSTALL_SUBDIR
#define POIS_PLUGIN_INSTALL_SUBDIR "lib/pois"
#endif

namespace pois {

namespace fs = std::filesystem;

namespace {

fs::path executable_directory() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

bool is_path_like(const std::string& plugin) {
  return plugin.find('/') != std::string::npos || plugin.ends_with(".so");
}

void add_unique(std::vector<fs::path>& dirs, const fs::path& d) {
  if (d.empty()) return;
  std::error_code ec;
  if (!fs::is_directory(d, ec)) return;
  fs::path c = fs::weakly_canonical(d, ec);
  if (ec) c = d;
  for (const auto& e : dirs)
    if (e == c) return;
  dirs.push_back(c);
}

}  // namespace

Registry::Registry(std::vector<fs::path> first) {
  for (const auto& d : first) add_unique(directories_, d);
  for (const auto& d : standard_directories()) add_unique(directories_, d);
}

std::vector<fs::path> Registry::standard_directories() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("POIS_PLUGIN_PATH")) {
    std::string s(env);
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t end = s.find(':', start);
      if (end == std::string::npos) end = s.size();
      add_unique(dirs, s.substr(start, end - start));
      start = end + 1;
    }
  }
  const fs::path exe_dir = executable_directory();
  if (!exe_dir.empty()) add_unique(dirs, exe_dir.parent_path() / POIS_PLUGIN_INSTALL_SUBDIR);
  // The build tree only for programs of the build tree (an installed pois never looks
  // there, even while the build tree still exists).
  std::error_code ec;
  const fs::path build_bin = fs::weakly_canonical(POIS_BUILD_BIN_DIR, ec);
  const bool in_build_tree = !exe_dir.empty() && (exe_dir == build_bin);
  if (in_build_tree) add_unique(dirs, POIS_BUILD_PLUGIN_DIR);
  return dirs;
}

namespace {

// Levenshtein distance with adjacent transpositions (optimal string alignment): the slips
// of typing a name.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] =
          std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// "; did you mean "x"?" with the plugin names of `directories` nearest to `plugin`, when
// they are near enough to be a slip (at most 2 edits, or a third of a longer name); else "".
std::string suggestion(const std::string& plugin, const std::vector<fs::path>& directories) {
  const std::size_t most = std::max<std::size_t>(2, plugin.size() / 3);
  std::size_t best = most + 1;
  std::set<std::string> nearest;
  for (const auto& d : directories) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(d, ec)) {
      const std::string name = plugin_name_from_path(entry.path());
      if (name.empty()) continue;
      const std::size_t distance = edit_distance(plugin, name);
      if (distance < best) best = distance, nearest.clear();
      if (distance == best) nearest.insert(name);
    }
  }
  if (nearest.empty()) return "";
  const std::vector<std::string> names(nearest.begin(), nearest.end());
  std::string text = "; did you mean ";
  for (std::size_t i = 0; i < names.size(); ++i)
    text += std::string(i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + "\"" + names[i] + "\"";
  return text + "?";
}

}  // namespace

fs::path Registry::locate(const std::string& plugin, const fs::path& base) const {
  if (is_path_like(plugin)) {
    fs::path p(plugin);
    if (p.is_relative() && !base.empty()) p = base / p;
    if (const std::string problem = not_a_regular_file(p); !problem.empty())
      throw PluginLoadError("plugin library " + p.string() + " " + problem);
    return p;
  }
  const std::string file = "pois-" + plugin + ".so";
  for (const auto& d : directories_) {
    std::error_code ec;
    if (fs::is_regular_file(d / file, ec)) return d / file;
  }
  std::ostringstream os;
  os << "no plugin library \"" << plugin << "\" (" << file << ") in ";
  if (directories_.empty()) os << "any plugin directory (none exists)";
  for (std::size_t i = 0; i < directories_.size(); ++i) os << (i ? ", " : "") << directories_[i].string();
  const std::string near = suggestion(plugin, directories_);
  os << (near.empty() ? "; set" : near + " Otherwise set")
     << " [plugins] paths in the manifest or POIS_PLUGIN_PATH";
  throw PluginLoadError(os.str());
}

std::shared_ptr<PluginLibrary> Registry::load(const std::string& plugin, const fs::path& base) {
  fs::path p = locate(plugin, base);
  std::error_code ec;
  fs::path key = fs::weakly_canonical(p, ec);
  if (ec) key = p;
  auto it = loaded_.find(key);
  if (it != loaded_.end()) return it->second;
  auto lib = PluginLibrary::load(key);
  loaded_.emplace(key, lib);
  return lib;
}

namespace {
// Every plugin library of the search directories in search order, sorted within each.
std::vector<fs::path> every_library(const std::vector<fs::path>& directories) {
  std::vector<fs::path> out;
  for (const auto& d : directories) {
    std::vector<fs::path> here;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(d, ec)) {
      if (!entry.is_regular_file()) continue;
      std::string name = plugin_name_from_path(entry.path());
      if (!name.empty()) here.push_back(entry.path());
    }
    std::sort(here.begin(), here.end());
    out.insert(out.end(), here.begin(), here.end());
  }
  return out;
}
}  // namespace

std::vector<fs::path> Registry::discover() const {
  std::vector<fs::path> out;
  std::set<std::string> seen;
  for (const auto& p : every_library(directories_))
    if (seen.insert(plugin_name_from_path(p)).second) out.push_back(p);
  return out;
}

std::vector<Registry::Shadowed> Registry::shadowed() const {
  std::vector<Shadowed> out;
  std::map<std::string, fs::path> first;
  for (const auto& p : every_library(directories_)) {
    const auto [it, inserted] = first.emplace(plugin_name_from_path(p), p);
    if (!inserted) out.push_back({p, it->second});
  }
  return out;
}

namespace {

// list_without_loading() of a library, remembered per file (path, size, modification
// time) for the whole process: resolving a manifest reads every library's symbol table to
// find its algorithm, and tests resolve thousands of manifests.
std::vector<std::string> listed_algorithms(const fs::path& library) {
  struct Entry {
    std::uintmax_t size;
    fs::file_time_type time;
    std::vector<std::string> algorithms;
  };
  static std::mutex mutex;
  static std::map<fs::path, Entry> cache;
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(library, ec);
  const fs::file_time_type time = fs::last_write_time(library, ec);
  {
    std::lock_guard lock(mutex);
    if (auto it = cache.find(library);
        it != cache.end() && it->second.size == size && it->second.time == time)
      return it->second.algorithms;
  }
  std::vector<std::string> algorithms;
  try {
    for (const auto& [kind, name] : PluginLibrary::list_without_loading(library))
      if (kind == Kind::algorithm) algorithms.push_back(name);
  } catch (const std::exception&) {
    return {};  // unreadable: not a provider (pois plugins reports it)
  }
  std::lock_guard lock(mutex);
  cache[library] = {size, time, algorithms};
  return algorithms;
}

}  // namespace

const std::vector<std::pair<fs::path, std::vector<std::string>>>& Registry::algorithm_listing() const {
  if (!algorithms_) {
    algorithms_.emplace();
    for (const auto& library : discover()) algorithms_->emplace_back(library, listed_algorithms(library));
  }
  return *algorithms_;
}

std::vector<fs::path> Registry::algorithm_libraries(std::string_view name) const {
  std::vector<fs::path> out;
  for (const auto& [library, names] : algorithm_listing())
    if (std::find(names.begin(), names.end(), name) != names.end()) out.push_back(library);
  return out;
}

std::vector<std::string> Registry::algorithm_names() const {
  std::vector<std::string> out;
  for (const auto& [library, names] : algorithm_listing())
    for (const auto& n : names)
      if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  return out;
}

std::vector<Registry::ShadowedAlgorithm> Registry::shadowed_algorithms() const {
  std::vector<ShadowedAlgorithm> out;
  for (const auto& name : algorithm_names()) {
    const auto libraries = algorithm_libraries(name);
    for (std::size_t i = 1; i < libraries.size(); ++i) out.push_back({name, libraries[i], libraries[0]});
  }
  return out;
}

}  // namespace pois
