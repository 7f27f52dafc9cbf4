// A settings struct declared once: each field bound by member pointer to its declared
// parameter (name, default, range, description). The one declaration gives validation
// (params()), defaults (the struct the schema was made with), reading (read()), writing
// (values(), for the run directory's manifest copy), the docs listing and the list of
// settings that do not change a run's numbers (results_neutral()).
//
//   SettingsSchema<RunSettings>(RunSettings{})
//       .integer("episodes", &RunSettings::episodes, "episodes per iteration").range(1, 1e7)
//       .integer("threads", &RunSettings::threads, "threads").range(0, 1024).results_neutral();
#pragma once

#include <concepts>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "pois/params.hpp"

namespace pois {

template <class T>
class SettingsSchema {
 public:
  struct Field {
    std::string name;
    bool affects_results = true;
    std::function<void(const Params&, T&)> read;  // from validated values
    std::function<ParamValue(const T&)> value;    // the field as a parameter value
    std::function<std::string(const T&)> check;   // empty or a refusal (derived quantities)
  };

  explicit SettingsSchema(T defaults = T{}) : defaults_(std::move(defaults)) {}

  // An integer field of any integral type. A type narrower than the manifest's 64-bit
  // integers bounds the declared range (an unsigned one from 0), so reading never wraps.
  template <std::integral I>
  requires(!std::same_as<I, bool>) SettingsSchema& integer(std::string name, I T::*member,
                                                           std::string description) {
    schema_.integer(name, static_cast<std::int64_t>(defaults_.*member), std::move(description));
    if constexpr (sizeof(I) < sizeof(std::int64_t))
      schema_.range(static_cast<double>(std::numeric_limits<I>::min()),
                    static_cast<double>(std::numeric_limits<I>::max()));
    else if constexpr (std::is_unsigned_v<I>)
      schema_.at_least(0);
    return add(
        std::move(name),
        [member](const Params& p, const std::string& n, T& t) { t.*member = static_cast<I>(p.integer(n)); },
        [member](const T& t) { return ParamValue(static_cast<std::int64_t>(t.*member)); });
  }
  SettingsSchema& real(std::string name, double T::*member, std::string description) {
    schema_.real(name, defaults_.*member, std::move(description));
    return add(
        std::move(name), [member](const Params& p, const std::string& n, T& t) { t.*member = p.real(n); },
        [member](const T& t) { return ParamValue(t.*member); });
  }
  SettingsSchema& boolean(std::string name, bool T::*member, std::string description) {
    schema_.boolean(name, defaults_.*member, std::move(description));
    return add(
        std::move(name), [member](const Params& p, const std::string& n, T& t) { t.*member = p.boolean(n); },
        [member](const T& t) { return ParamValue(t.*member); });
  }
  SettingsSchema& string(std::string name, std::string T::*member, std::string description) {
    schema_.string(name, defaults_.*member, std::move(description));
    return add(
        std::move(name), [member](const Params& p, const std::string& n, T& t) { t.*member = p.string(n); },
        [member](const T& t) { return ParamValue(t.*member); });
  }
  // A field of enum (or any equality-comparable) type spelled by the names given.
  template <class E>
  SettingsSchema& choice(std::string name, E T::*member, std::vector<std::pair<std::string, E>> spellings,
                         std::string description) {
    std::vector<std::string> names;
    std::string def;
    for (const auto& [n, v] : spellings) {
      names.push_back(n);
      if (v == defaults_.*member) def = n;
    }
    schema_.choice(name, def, std::move(names), std::move(description));
    auto read = [member, spellings](const Params& p, const std::string& n, T& t) {
      for (const auto& [s, v] : spellings)
        if (s == p.string(n)) t.*member = v;
    };
    auto value = [member, spellings](const T& t) {
      for (const auto& [s, v] : spellings)
        if (v == t.*member) return ParamValue(s);
      return ParamValue(std::string());
    };
    return add(std::move(name), std::move(read), std::move(value));
  }

  // Range modifiers of the field declared last, as ParamSchema's.
  SettingsSchema& range(double lo, double hi, bool lo_exclusive = false, bool hi_exclusive = false) {
    schema_.range(lo, hi, lo_exclusive, hi_exclusive);
    return *this;
  }
  SettingsSchema& at_least(double lo) {
    schema_.at_least(lo);
    return *this;
  }
  SettingsSchema& greater_than(double lo) {
    schema_.greater_than(lo);
    return *this;
  }
  SettingsSchema& at_most(double hi) {
    schema_.at_most(hi);
    return *this;
  }
  // Changing the field declared last leaves every iteration's numbers as they are (speed,
  // where the output goes, how many iterations): a resume may change it, the manifest's
  // fingerprint leaves it out.
  SettingsSchema& results_neutral() {
    fields_.back().affects_results = false;
    return *this;
  }
  // A check of the field declared last beyond its range, on the settings read (e.g. a
  // quantity derived from it must stay finite): a non-empty message refuses the value.
  SettingsSchema& check(std::function<std::string(const T&)> refusal) {
    fields_.back().check = std::move(refusal);
    return *this;
  }

  const ParamSchema& params() const { return schema_; }
  const T& defaults() const { return defaults_; }
  const std::vector<Field>& fields() const { return fields_; }

  // The settings from validated values; fields `params` lacks keep the defaults. Throws
  // ParamError when a check refuses a value.
  T read(const Params& params) const {
    T t = defaults_;
    for (const auto& f : fields_)
      if (params.contains(f.name)) f.read(params, t);
    for (const auto& f : fields_)
      if (f.check && params.contains(f.name))
        if (std::string why = f.check(t); !why.empty()) throw ParamError(f.name, why);
    return t;
  }

  // Every field of `t` as parameter values, in declaration order.
  std::vector<std::pair<std::string, ParamValue>> values(const T& t) const {
    std::vector<std::pair<std::string, ParamValue>> out;
    for (const auto& f : fields_) out.emplace_back(f.name, f.value(t));
    return out;
  }

  // Names of the fields marked results_neutral(), in declaration order.
  std::vector<std::string> neutral_fields() const {
    std::vector<std::string> out;
    for (const auto& f : fields_)
      if (!f.affects_results) out.push_back(f.name);
    return out;
  }

 private:
  template <class Read, class Value>
  SettingsSchema& add(std::string name, Read read, Value value) {
    Field f;
    f.name = name;
    f.read = [read = std::move(read), name](const Params& p, T& t) { read(p, name, t); };
    f.value = std::move(value);
    fields_.push_back(std::move(f));
    return *this;
  }

  T defaults_;
  ParamSchema schema_;
  std::vector<Field> fields_;
};

}  // namespace pois
