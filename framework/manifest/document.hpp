// A manifest as parsed TOML, with every node's source position, after command-line
// overrides. Semantic checks live in resolve.hpp.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "core/errors.hpp"

namespace pois {

class ManifestDocument {
 public:
  // Throws InputError("FILE:LINE:COL: message") on unreadable files and TOML syntax errors.
  static ManifestDocument parse_file(const std::filesystem::path& path);
  // `source_name` stands for the file in messages (e.g. "<default experiment>").
  static ManifestDocument parse_string(std::string_view text, std::string source_name,
                                       std::filesystem::path base_directory);

  // "--set a.b.c=value": the value is read as a TOML value (1, 0.5, true, "x", [1, 2]) or,
  // if it is not one, as a bare string. Errors name the flag.
  // Switching a slot's component ("--set step.component=fixed" or "step.plugin=...", to
  // another value than the file's) drops the parameters the file gave that table, which
  // belonged to the old component; keys given by --set flags stay. notes() says what went.
  void apply_override(std::string_view assignment);
  // The key path an assignment sets, exactly as apply_override reads it: the text before
  // the first '=' (all of it when there is none). Commands that set some keys themselves
  // compare against this to refuse an override they would replace.
  static std::string override_path(std::string_view assignment);
  const std::vector<std::string>& notes() const { return notes_; }

  const toml::table& root() const { return root_; }
  const std::string& source_name() const { return source_name_; }
  // Directory that relative paths in the manifest are relative to.
  const std::filesystem::path& base_directory() const { return base_directory_; }

  // Where `node` (reached by the dotted `path`) came from: the --set flag that gave it,
  // or its position in the file.
  SourceLocation location(const toml::node& node, std::string_view path) const;
  // Position of the document itself (line 1, column 1).
  SourceLocation start() const { return {source_name_, 1, 1}; }

 private:
  toml::table root_;
  std::string source_name_;
  std::filesystem::path base_directory_;
  std::map<std::string, std::string, std::less<>> overrides_;  // path -> "--set path=value"
  std::vector<std::string> notes_;
};

}  // namespace pois
