// Construction: the schema's defaults construct, and every declared range and choice list
// is what the host enforces: refused just outside, accepted and constructible at its edges.
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "conformance/checks.hpp"
#include "core/count.hpp"
#include "core/errors.hpp"

namespace pois::conformance {

namespace {

const char* const defaults_check = "defaults construct";
const char* const ranges_check = "declared ranges refused just outside";
const char* const edges_check = "declared ranges construct at their edges";

// A factory may refuse a value inside its declared range only because of another
// parameter (a combination the schema cannot express); it says so with a ParamError
// naming that other parameter.
bool refused_for_another_parameter(const std::string& problem, const std::string& name) {
  const auto parsed = ParamError::parse(problem);
  return parsed && parsed->first != name;
}

struct Probe {
  ParamValue value;
  std::string text;
};

// The real just inside an exclusive lower bound m: the next double, except above 0, where
// it is the smallest normal double: a subnormal has lost its precision and 1/x of it
// overflows, so "x > 0" never means one.
double just_above(double m) {
  return m == 0.0 ? std::numeric_limits<double>::min()
                  : std::nextafter(m, std::numeric_limits<double>::infinity());
}

// The values just outside and at the edges (inside) of a bounded parameter.
void bound_probes(const ParamSpec& s, std::vector<Probe>& outside, std::vector<Probe>& edges) {
  auto as_value = [&](double x) -> Probe {
    if (s.type == ParamType::integer) {
      const auto i = static_cast<std::int64_t>(x);
      return {ParamValue(i), std::to_string(i)};
    }
    if (s.type == ParamType::real) return {ParamValue(x), format_real(x)};
    std::vector<double> list =
        s.default_value ? std::get<std::vector<double>>(*s.default_value) : std::vector<double>{};
    if (list.empty()) list.assign(s.min_length.value_or(1) ? s.min_length.value_or(1) : 1, x);
    list[0] = x;
    return {ParamValue(list), format_param_value(ParamValue(list))};
  };
  const bool integer = s.type == ParamType::integer;
  const double inf = std::numeric_limits<double>::infinity();
  constexpr double int_limit = 9.0e18;  // stays inside int64 after +-1
  if (s.min && std::isfinite(*s.min) && std::abs(*s.min) < int_limit) {
    const double m = *s.min;
    if (integer) {
      outside.push_back(as_value(s.min_exclusive ? std::floor(m) : std::ceil(m) - 1));
      edges.push_back(as_value(s.min_exclusive ? std::floor(m) + 1 : std::ceil(m)));
    } else {
      outside.push_back(as_value(s.min_exclusive ? m : std::nextafter(m, -inf)));
      edges.push_back(as_value(s.min_exclusive ? just_above(m) : m));
    }
  }
  if (s.max && std::isfinite(*s.max) && std::abs(*s.max) < int_limit) {
    const double m = *s.max;
    if (integer) {
      outside.push_back(as_value(s.max_exclusive ? std::ceil(m) : std::floor(m) + 1));
      edges.push_back(as_value(s.max_exclusive ? std::ceil(m) - 1 : std::floor(m)));
    } else {
      outside.push_back(as_value(s.max_exclusive ? m : std::nextafter(m, inf)));
      edges.push_back(as_value(s.max_exclusive ? -just_above(-m) : m));
    }
  }
}

// A string no choice list declares.
std::string undeclared_choice(const ParamSpec& s) {
  std::string v = "not-a-declared-choice";
  for (bool clash = true; clash;) {
    clash = false;
    for (const auto& c : s.choices)
      if (c == v) {
        v += "-";
        clash = true;
      }
  }
  return v;
}

}  // namespace

CheckResults check_construction(const ComponentMaker& maker, const Params& given, bool& usable) {
  // Empty when the component constructs with `params`; otherwise why not.
  auto construct_problem = [&maker](const Params& params) -> std::string {
    try {
      ComponentMaker m{maker.library, maker.info, params};
      m.make(test_context(maker.info.kind));
      return {};
    } catch (const ComponentError& e) {
      return e.message();
    } catch (const std::exception& e) {
      return e.what();
    }
  };
  return check_construction(maker.info.name, maker.info.schema, maker.params, given, construct_problem,
                            usable);
}

CheckResults check_construction(const std::string& name, const ParamSchema& schema, const Params& params,
                                const Params& given, const ConstructProblem& construct_problem, bool& usable,
                                const std::string& given_source) {
  CheckResults out;
  usable = false;

  // Defaults: each within its own declaration, and all together constructible.
  std::vector<std::string> missing;
  for (const auto& s : schema.specs()) {
    if (given.contains(s.name)) continue;
    if (!s.default_value) {
      missing.push_back(s.name);
      continue;
    }
    if (std::string e = s.check(*s.default_value); !e.empty()) {
      out.push_back(failed(defaults_check, "the default of '" + s.name + "' " + e));
      return out;
    }
  }
  if (!missing.empty()) {
    std::string names;
    for (const auto& n : missing) names += (names.empty() ? "'" : ", '") + n + "'";
    out.push_back({defaults_check, Outcome::skip,
                   "required " + names +
                       " (no default): give a value with --param NAME=VALUE and --component " + name +
                       "; the other checks are skipped"});
    return out;
  }
  if (std::string p = construct_problem(params); !p.empty()) {
    out.push_back(failed(defaults_check, "the factory refused the defaults: " + p));
    return out;
  }
  out.push_back(passed(defaults_check, given.values().empty()
                                           ? "with the schema's defaults"
                                           : "with " + given_source + " over the defaults"));
  usable = true;

  // Ranges: what the host's validation (ParamSpec::check, as for a manifest) refuses, and
  // what the factory must then accept.
  std::vector<std::string> refusals, edge_problems;
  std::size_t outside_count = 0, edge_count = 0;
  for (const auto& s : schema.specs()) {
    const bool bounded_type =
        s.type == ParamType::integer || s.type == ParamType::real || s.type == ParamType::real_list;
    if ((s.min || s.max) && !bounded_type)
      refusals.push_back("'" + s.name + "' declares range " + s.range_text() + " on a " +
                         param_type_name(s.type) +
                         ", which no range applies to (is the range modifier after the wrong parameter?)");
    if (!s.choices.empty() && s.type != ParamType::string)
      refusals.push_back("'" + s.name + "' declares choices on a " + std::string(param_type_name(s.type)) +
                         ", which only strings take");
    if (s.min_length && s.type != ParamType::real_list)
      refusals.push_back("'" + s.name + "' declares a minimum length on a " +
                         std::string(param_type_name(s.type)));

    std::vector<Probe> outside, edges;
    if (bounded_type) bound_probes(s, outside, edges);
    if (s.type == ParamType::string && !s.choices.empty()) {
      const std::string bad = undeclared_choice(s);
      outside.push_back({ParamValue(bad), "\"" + bad + "\""});
      for (const auto& c : s.choices) edges.push_back({ParamValue(c), "\"" + c + "\""});
    }
    if (s.type == ParamType::real_list && s.min_length && *s.min_length > 0) {
      std::vector<double> shorter(*s.min_length - 1, s.min && std::isfinite(*s.min) ? *s.min + 1.0 : 0.0);
      outside.push_back({ParamValue(shorter), format_param_value(ParamValue(shorter))});
    }
    for (const auto& probe : outside) {
      ++outside_count;
      if (s.check(probe.value).empty())
        refusals.push_back("'" + s.name + "' = " + probe.text + " is accepted, outside " + s.range_text());
    }
    for (const auto& probe : edges) {
      ++edge_count;
      if (std::string e = s.check(probe.value); !e.empty()) {
        edge_problems.push_back("'" + s.name + "' = " + probe.text +
                                " is refused by its own declaration: " + e);
        continue;
      }
      Params p = params;
      p.set(s.name, probe.value);
      const std::string problem = construct_problem(p);
      if (!problem.empty() && !refused_for_another_parameter(problem, s.name))
        edge_problems.push_back("'" + s.name + "' = " + probe.text + " (inside " + s.range_text() +
                                ") is refused by the factory: " + problem);
    }
  }
  auto summary = [](const std::vector<std::string>& problems) {
    std::string text = problems.front();
    if (problems.size() > 1) text += " (and " + std::to_string(problems.size() - 1) + " more)";
    return text;
  };
  if (!refusals.empty())
    out.push_back(failed(ranges_check, summary(refusals)));
  else
    out.push_back(passed(ranges_check, outside_count ? count(outside_count, "value") + " just outside"
                                                     : "no ranges or choices declared"));
  if (!edge_problems.empty())
    out.push_back(failed(edges_check, summary(edge_problems)));
  else
    out.push_back(passed(edges_check, edge_count ? std::to_string(edge_count) + " edge values construct"
                                                 : "no ranges or choices declared"));
  return out;
}

}  // namespace pois::conformance
