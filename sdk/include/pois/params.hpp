// Declared component parameters (OMPL-style declareParam) and the validated values a
// component receives. Only std types cross the plugin boundary.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace pois {

enum class ParamType { boolean, integer, real, string, real_list };

inline const char* param_type_name(ParamType t) {
  switch (t) {
    case ParamType::boolean:
      return "boolean";
    case ParamType::integer:
      return "integer";
    case ParamType::real:
      return "real";
    case ParamType::string:
      return "string";
    case ParamType::real_list:
      return "list of reals";
  }
  return "?";
}

// Shortest text that reads back as the same double ("0.4", not "0.40000000000000002").
inline std::string format_real(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

inline ParamType param_value_type(const ParamValue& v) {
  return static_cast<ParamType>(v.index());
}

inline std::string format_param_value(const ParamValue& v) {
  std::ostringstream os;
  os.precision(17);
  switch (param_value_type(v)) {
    case ParamType::boolean:
      os << (std::get<bool>(v) ? "true" : "false");
      break;
    case ParamType::integer:
      os << std::get<std::int64_t>(v);
      break;
    case ParamType::real:
      os << format_real(std::get<double>(v));
      break;
    case ParamType::string:
      os << '"' << std::get<std::string>(v) << '"';
      break;
    case ParamType::real_list: {
      os << '[';
      const auto& l = std::get<std::vector<double>>(v);
      for (std::size_t i = 0; i < l.size(); ++i) os << (i ? ", " : "") << format_real(l[i]);
      os << ']';
      break;
    }
  }
  return os.str();
}

// One declared parameter. Bounds apply to integers, reals and every element of a list.
// Reals are finite unless `allow_infinite`: an open-ended range says "no bound", not
// "inf is a value"; a component for which inf means something declares it.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::real;
  std::optional<ParamValue> default_value;  // empty: the manifest must give it
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;
  bool allow_infinite = false;            // reals and list elements: inf and -inf accepted
  std::vector<std::string> choices;       // strings only; empty: any string
  std::optional<std::size_t> min_length;  // lists only
  std::string description;

  // Empty when `v` satisfies the declaration, otherwise a message such as
  // "must be in [0, 1], got 2".
  std::string check(const ParamValue& v) const {
    if (param_value_type(v) != type)
      return std::string("expects a ") + param_type_name(type) + ", got a " +
             param_type_name(param_value_type(v));
    auto bounded = [&](double x, const std::string& got) -> std::string {
      if (std::isnan(x)) return "must be a number, got nan";
      if (std::isinf(x) && !allow_infinite) return "must be finite, got " + format_real(x);
      bool lo_ok = !min || (min_exclusive ? x > *min : x >= *min);
      bool hi_ok = !max || (max_exclusive ? x < *max : x <= *max);
      if (lo_ok && hi_ok) return {};
      return "must be " + range_text() + ", got " + got;
    };
    switch (type) {
      case ParamType::integer: {
        const std::int64_t i = std::get<std::int64_t>(v);
        return bounded(static_cast<double>(i), std::to_string(i));
      }
      case ParamType::real:
        return bounded(std::get<double>(v), format_real(std::get<double>(v)));
      case ParamType::string: {
        if (choices.empty()) return {};
        for (const auto& c : choices)
          if (c == std::get<std::string>(v)) return {};
        return "must be one of " + choices_text() + ", got \"" + std::get<std::string>(v) + "\"";
      }
      case ParamType::real_list: {
        const auto& l = std::get<std::vector<double>>(v);
        if (min_length && l.size() < *min_length)
          return "needs at least " + std::to_string(*min_length) + " elements, got " +
                 std::to_string(l.size());
        for (std::size_t i = 0; i < l.size(); ++i) {
          auto e = bounded(l[i], format_real(l[i]));
          if (!e.empty()) return "element " + std::to_string(i) + " " + e;
        }
        return {};
      }
      case ParamType::boolean:
        return {};
    }
    return {};
  }

  // "in [0, 1]", "> 0", "any"; used by messages, `pois plugins --verbose` and docs.
  std::string range_text() const {
    std::ostringstream os;
    if (min && max)
      os << "in " << (min_exclusive ? '(' : '[') << bound_text(*min) << ", " << bound_text(*max)
         << (max_exclusive ? ')' : ']');
    else if (min)
      os << (min_exclusive ? "> " : ">= ") << bound_text(*min);
    else if (max)
      os << (max_exclusive ? "< " : "<= ") << bound_text(*max);
    else if (!choices.empty())
      os << "one of " << choices_text();
    else
      os << "any";
    return os.str();
  }

  // Whole bounds as integers ("10000000", not "1e+07").
  static std::string bound_text(double x) {
    if (x == std::floor(x) && std::abs(x) < 9007199254740992.0)
      return std::to_string(static_cast<std::int64_t>(x));
    return format_real(x);
  }

  std::string choices_text() const {
    std::string s;
    for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", \"" : "\"") + choices[i] + "\"";
    return s;
  }
};

// A component's declared parameters, built fluently:
//   ParamSchema().real("delta", 0.4, "confidence").range(0, 1, true, false)
// Range modifiers apply to the parameter declared last.
class ParamSchema {
 public:
  ParamSchema& boolean(std::string name, bool def, std::string description) {
    return add(std::move(name), ParamType::boolean, ParamValue(def), std::move(description));
  }
  ParamSchema& integer(std::string name, std::int64_t def, std::string description) {
    return add(std::move(name), ParamType::integer, ParamValue(def), std::move(description));
  }
  ParamSchema& real(std::string name, double def, std::string description) {
    return add(std::move(name), ParamType::real, ParamValue(def), std::move(description));
  }
  ParamSchema& string(std::string name, std::string def, std::string description) {
    return add(std::move(name), ParamType::string, ParamValue(std::move(def)), std::move(description));
  }
  ParamSchema& choice(std::string name, std::string def, std::vector<std::string> choices,
                      std::string description) {
    add(std::move(name), ParamType::string, ParamValue(std::move(def)), std::move(description));
    specs_.back().choices = std::move(choices);
    return *this;
  }
  ParamSchema& real_list(std::string name, std::vector<double> def, std::string description) {
    return add(std::move(name), ParamType::real_list, ParamValue(std::move(def)), std::move(description));
  }
  // The last declared parameter has no default: a manifest must set it.
  ParamSchema& required() {
    last().default_value.reset();
    return *this;
  }
  ParamSchema& range(double lo, double hi, bool lo_exclusive = false, bool hi_exclusive = false) {
    last().min = lo;
    last().max = hi;
    last().min_exclusive = lo_exclusive;
    last().max_exclusive = hi_exclusive;
    return *this;
  }
  ParamSchema& at_least(double lo) {
    last().min = lo;
    last().min_exclusive = false;
    return *this;
  }
  ParamSchema& greater_than(double lo) {
    last().min = lo;
    last().min_exclusive = true;
    return *this;
  }
  ParamSchema& at_most(double hi) {
    last().max = hi;
    last().max_exclusive = false;
    return *this;
  }
  ParamSchema& min_length(std::size_t n) {
    last().min_length = n;
    return *this;
  }
  // The last declared real (or list) also accepts inf and -inf, within its range.
  ParamSchema& allow_infinite() {
    last().allow_infinite = true;
    return *this;
  }

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(std::string_view name) const {
    for (const auto& s : specs_)
      if (s.name == name) return &s;
    return nullptr;
  }

 private:
  ParamSchema& add(std::string name, ParamType type, ParamValue def, std::string description) {
    for (const auto& s : specs_)
      if (s.name == name) throw std::logic_error("parameter '" + name + "' declared twice");
    ParamSpec s;
    s.name = std::move(name);
    s.type = type;
    s.default_value = std::move(def);
    s.description = std::move(description);
    specs_.push_back(std::move(s));
    return *this;
  }
  ParamSpec& last() {
    if (specs_.empty()) throw std::logic_error("range modifier before any parameter");
    return specs_.back();
  }
  std::vector<ParamSpec> specs_;
};

// Thrown by a component's constructor to refuse one of its parameters, so that the host
// can point at that key in the manifest: what() reads "parameter 'NAME': MESSAGE" (the
// text survives the plugin boundary, where the exception's type does not).
class ParamError : public std::invalid_argument {
 public:
  ParamError(const std::string& name, const std::string& message)
      : std::invalid_argument("parameter '" + name + "': " + message) {}

  // The parameter name and message of a ParamError's what(), if `text` is one.
  static std::optional<std::pair<std::string, std::string>> parse(std::string_view text) {
    constexpr std::string_view head = "parameter '";
    if (text.substr(0, head.size()) != head) return std::nullopt;
    const std::size_t end = text.find("': ", head.size());
    if (end == std::string_view::npos || end == head.size()) return std::nullopt;
    return std::pair<std::string, std::string>(std::string(text.substr(head.size(), end - head.size())),
                                               std::string(text.substr(end + 3)));
  }
};

// Validated parameter values as a component receives them: every declared parameter is
// present with its declared type (the host fills defaults), so accessors only throw on a
// programming error (a name the component did not declare).
class Params {
 public:
  Params() = default;
  // The schema's defaults; parameters without a default are absent.
  static Params defaults(const ParamSchema& schema) {
    Params p;
    for (const auto& s : schema.specs())
      if (s.default_value) p.values_.emplace(s.name, *s.default_value);
    return p;
  }

  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }
  bool contains(std::string_view name) const { return values_.find(name) != values_.end(); }
  const std::map<std::string, ParamValue, std::less<>>& values() const { return values_; }

  bool boolean(std::string_view name) const { return get<bool>(name); }
  std::int64_t integer(std::string_view name) const { return get<std::int64_t>(name); }
  double real(std::string_view name) const { return get<double>(name); }
  const std::string& string(std::string_view name) const { return get<std::string>(name); }
  const std::vector<double>& real_list(std::string_view name) const { return get<std::vector<double>>(name); }

 private:
  template <class T>
  const T& get(std::string_view name) const {
    auto it = values_.find(name);
    if (it == values_.end()) throw std::out_of_range("no parameter '" + std::string(name) + "'");
    if (const T* v = std::get_if<T>(&it->second)) return *v;
    throw std::invalid_argument("parameter '" + std::string(name) + "' has another type");
  }
  std::map<std::string, ParamValue, std::less<>> values_;
};

}  // namespace pois
