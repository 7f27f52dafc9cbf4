#include <cstdio>
#include <iostream>
#include <sstream>

#include "algorithms/algorithm.hpp"
#include "commands.hpp"
#include "core/errors.hpp"
#include "manifest/resolve.hpp"
#include "registry/registry.hpp"

namespace pois::app {

namespace {

std::string default_text(const ParamSpec& s) {
  return s.default_value ? format_param_value(*s.default_value) : "(required)";
}

void print_schema(const ParamSchema& schema, const char* indent) {
  if (schema.specs().empty()) {
    std::printf("%s(no parameters)\n", indent);
    return;
  }
  for (const auto& s : schema.specs())
    std::printf("%s%-24s %-13s default %-12s %-22s %s\n", indent, s.name.c_str(), param_type_name(s.type),
                default_text(s).c_str(), s.range_text().c_str(), s.description.c_str());
}

}  // namespace

int plugins_command(bool verbose, const std::vector<std::string>& paths) {
  std::vector<std::filesystem::path> first(paths.begin(), paths.end());
  for (const auto& p : first) {
    std::error_code ec;
    if (!std::filesystem::is_directory(p, ec)) {
      std::cerr << "--path " << p.string() << ": not a directory\n";
      return exit_bad_input;
    }
  }
  Registry registry(first);
  int status = exit_success;

  std::printf("Plugin directories (searched in this order):\n");
  for (const auto& d : registry.directories()) std::printf("  %s\n", d.string().c_str());
  const auto libraries = registry.discover();
  if (libraries.empty()) std::printf("  (no plugin libraries found)\n");

  for (const auto& path : libraries) {
    const std::string name = plugin_name_from_path(path);
    std::printf("\nplugin %s  (%s)\n", name.c_str(), path.string().c_str());
    try {
      if (!verbose) {
        for (const auto& [kind, component] : PluginLibrary::list_without_loading(path))
          std::printf("  %-24s %s\n", component.c_str(), std::string(kind_name(kind)).c_str());
        continue;
      }
      auto lib = registry.load(path.string());
      for (const auto& c : lib->components()) {
        std::printf("  %s  [%s]  %s\n", c.name.c_str(), std::string(kind_name(c.kind)).c_str(), c.summary.c_str());
        print_schema(c.schema, "      ");
      }
    } catch (const std::exception& e) {
      std::fflush(stdout);
      std::cerr << "  error: " << e.what() << "\n";
      status = exit_bad_input;
    }
  }

  if (verbose) {
    std::printf("\nbuilt-in algorithms ([algorithm] name = ...):\n");
    for (const auto& a : algorithm_catalogue()) {
      std::printf("  %s  %s\n", a.name.c_str(), a.summary.c_str());
      print_schema(a.schema, "      ");
      for (const auto& slot : a.slots) {
        std::string kinds;
        for (Kind k : slot.kinds) kinds += (kinds.empty() ? "" : " | ") + std::string(kind_name(k));
        std::printf("      slot [%s]: %s%s  %s\n", slot.name.c_str(), kinds.c_str(),
                    slot.default_plugin.empty()
                        ? " (required)"
                        : (" (default " + slot.default_plugin + "/" + slot.default_component + ")").c_str(),
                    slot.description.c_str());
      }
    }
    std::printf("\n[run]:\n");
    print_schema(run_schema(), "      ");
  }
  return status;
}

}  // namespace pois::app
