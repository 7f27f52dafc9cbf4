// Host error types. InputError is a refusal of user input (exit code 2); ComponentError
// is a failure inside a plugin component, translated while its library is loaded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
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

// An exception escaped a plugin component; `origin` is "plugin/component", `method` the
// interface method that threw ("step", "forward", ...). The sampler and the run loop add
// where in the run it happened (context(): "iteration 3, episode 17").
class ComponentError : public std::runtime_error {
 public:
  ComponentError(const std::string& origin, const std::string& message, const std::string& method = "",
                 std::optional<std::size_t> lane = std::nullopt, const std::string& context = "")
      : std::runtime_error(compose(origin, message, method, context)),
        origin_(origin),
        message_(message),
        method_(method),
        context_(context),
        lane_(lane) {}
  const std::string& origin() const { return origin_; }
  // The component's own text, without "component ORIGIN...: ".
  const std::string& message() const { return message_; }
  const std::string& method() const { return method_; }
  const std::string& context() const { return context_; }
  // The lane of an environment's lane step that failed, when the environment says so.
  std::optional<std::size_t> lane() const { return lane_; }
  // The same error, placed in the run: `outer` goes before any context it already has.
  ComponentError within(const std::string& outer) const {
    return ComponentError(origin_, message_, method_, lane_,
                          context_.empty() ? outer : outer + ", " + context_);
  }

 private:
  static std::string compose(const std::string& origin, const std::string& message, const std::string& method,
                             const std::string& context) {
    std::string text = "component " + origin;
    if (!method.empty()) text += ", " + method + "()";
    if (!context.empty()) text += " in " + context;
    return text + ": " + message;
  }
  std::string origin_, message_, method_, context_;
  std::optional<std::size_t> lane_;
};

}  // namespace pois
