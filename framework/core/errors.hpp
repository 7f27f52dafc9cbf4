// Host error types. InputError is a refusal of user input (exit code 2); ComponentError
// is a failure inside a plugin component, translated while its library is loaded.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace pois {

// Where a piece of input came from: a manifest file position, or a command-line flag
// (file = "--set run.seed=x", line 0).
struct SourceLocation {
  std::string file;
  std::uint32_t line = 0;
  std::uint32_t column = 0;

  std::string str() const {
    if (line == 0) return file;
    return file + ":" + std::to_string(line) + ":" + std::to_string(column);
  }
};

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, const std::string& message)
      : std::runtime_error(where.file.empty() ? message : where.str() + ": " + message),
        where_(std::move(where)),
        message_(message) {}
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// An exception escaped a plugin component; `origin` is "plugin/component". `parameter`
// names the parameter a pois::ParamError refused, or is empty.
class ComponentError : public std::runtime_error {
 public:
  ComponentError(const std::string& origin, const std::string& message, std::string parameter = {})
      : std::runtime_error("component " + origin + ": " + message), origin_(origin), parameter_(std::move(parameter)) {}
  const std::string& origin() const { return origin_; }
  const std::string& parameter() const { return parameter_; }

 private:
  std::string origin_;
  std::string parameter_;
};

}  // namespace pois
