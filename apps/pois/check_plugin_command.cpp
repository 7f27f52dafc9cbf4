// pois check-plugin LIBRARY [--component NAME]: conformance checks of a plugin's components
// and algorithms.
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "conformance/allocation_hook.hpp"
#include "conformance/check_algorithm.hpp"
#include "conformance/check_component.hpp"
#include "core/count.hpp"
#include "core/errors.hpp"
#include "registry/registry.hpp"

namespace pois::app {

namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

bool parse_real(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t == "inf" || t == "+inf") return out = INFINITY, true;
  if (t == "-inf") return out = -INFINITY, true;
  const char* end = t.data() + t.size();
  auto r = std::from_chars(t.data(), end, out);
  return r.ec == std::errc() && r.ptr == end && !t.empty();
}

// A --param value read as the declared type: true/false, an integer, a real, a string
// (quotes optional), or a list "[1, 2.5]". Throws InputError naming the flag.
ParamValue parse_param(const ParamSpec& spec, const std::string& flag, const std::string& text) {
  auto bad = [&](const std::string& why) { return InputError({flag, 0, 0}, why); };
  switch (spec.type) {
    case ParamType::boolean:
      if (text == "true") return true;
      if (text == "false") return false;
      throw bad("\"" + spec.name + "\" expects true or false, got \"" + text + "\"");
    case ParamType::integer: {
      std::int64_t v = 0;
      const std::string t = trim(text);
      auto r = std::from_chars(t.data(), t.data() + t.size(), v);
      if (r.ec != std::errc() || r.ptr != t.data() + t.size() || t.empty())
        throw bad("\"" + spec.name + "\" expects an integer, got \"" + text + "\"");
      return v;
    }
    case ParamType::real: {
      double v = 0;
      if (!parse_real(text, v)) throw bad("\"" + spec.name + "\" expects a real, got \"" + text + "\"");
      return v;
    }
    case ParamType::string: {
      std::string t = text;
      if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
      return t;
    }
    case ParamType::real_list: {
      std::string t = trim(text);
      if (t.size() < 2 || t.front() != '[' || t.back() != ']')
        throw bad("\"" + spec.name + "\" expects a list such as [1, 2.5], got \"" + text + "\"");
      std::vector<double> list;
      std::stringstream ss(t.substr(1, t.size() - 2));
      for (std::string item; std::getline(ss, item, ',');) {
        double v = 0;
        if (trim(item).empty() && list.empty() && ss.eof()) break;
        if (!parse_real(item, v))
          throw bad("\"" + spec.name + "\" expects reals in its list, got \"" + item + "\"");
        list.push_back(v);
      }
      return list;
    }
  }
  throw bad("unknown parameter type");
}

// The --param values for the component or algorithm `name` with settings `schema`.
Params given_params(const std::string& owner, const ParamSchema& schema,
                    const std::vector<std::string>& assignments) {
  Params out;
  for (const auto& a : assignments) {
    const std::string flag = "--param " + a;
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError({flag, 0, 0}, "expected NAME=VALUE");
    const std::string name = a.substr(0, eq);
    const ParamSpec* spec = schema.find(name);
    if (!spec) {
      std::string names;
      for (const auto& s : schema.specs()) names += (names.empty() ? "" : ", ") + s.name;
      throw InputError({flag, 0, 0}, owner + " has no parameter \"" + name + "\"" +
                                         (names.empty() ? " (it has none)" : " (it has " + names + ")"));
    }
    ParamValue v = parse_param(*spec, flag, a.substr(eq + 1));
    if (std::string e = spec->check(v); !e.empty()) throw InputError({flag, 0, 0}, "\"" + name + "\" " + e);
    out.set(name, std::move(v));
  }
  return out;
}

// Runs the checks of one component or algorithm in a child process, so that one that
// crashes (an assertion, a segfault) fails its checks instead of ending the command. The
// child sends each result as three tab-separated fields per line.
conformance::CheckResults run_isolated(const std::function<conformance::CheckResults()>& checks) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe() failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork() failed");
  if (pid == 0) {
    close(fds[0]);
    conformance::CheckResults results;
    try {
      results = checks();
    } catch (const std::exception& e) {
      results.push_back(conformance::failed("checks ran", std::string("threw: ") + e.what()));
    }
    std::string text;
    auto clean = [](std::string s) {
      for (char& c : s)
        if (c == '\t' || c == '\n') c = ' ';
      return s;
    };
    for (const auto& r : results)
      text +=
          std::to_string(static_cast<int>(r.outcome)) + "\t" + clean(r.check) + "\t" + clean(r.reason) + "\n";
    for (std::size_t done = 0; done < text.size();) {
      const ssize_t n = write(fds[1], text.data() + done, text.size() - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buffer[4096];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    text.append(buffer, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  conformance::CheckResults results;
  std::stringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const auto a = line.find('\t'), b = line.find('\t', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    results.push_back({line.substr(a + 1, b - a - 1),
                       static_cast<conformance::Outcome>(std::stoi(line.substr(0, a))), line.substr(b + 1)});
  }
  if (WIFSIGNALED(status))
    results.push_back(conformance::failed(
        "checks ran to the end", "the process died of signal " + std::to_string(WTERMSIG(status)) + " (" +
                                     strsignal(WTERMSIG(status)) + "); its message is above"));
  else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    results.push_back(conformance::failed(
        "checks ran to the end", "the process exited with status " + std::to_string(WEXITSTATUS(status))));
  return results;
}

const char* outcome_text(conformance::Outcome o) {
  switch (o) {
    case conformance::Outcome::pass:
      return "pass";
    case conformance::Outcome::fail:
      return "FAIL";
    case conformance::Outcome::skip:
      return "skip";
  }
  return "?";
}

// The checks keep every lane's trajectory (steps x lanes observations, several times over),
// so larger values would exhaust memory and be reported as the plugin's failure.
constexpr std::int64_t most_steps = 1000000, most_lanes = 4096, most_lane_steps = 1000000;

}  // namespace

int check_plugin_command(const CheckPluginOptions& options) {
  if (options.steps < 1 || options.steps > most_steps) {
    std::cerr << "--steps " << options.steps << ": must be in [1, " << most_steps << "]\n";
    return exit_bad_input;
  }
  if (options.lanes < 2 || options.lanes > most_lanes) {
    std::cerr << "--lanes " << options.lanes << ": must be in [2, " << most_lanes << "] (as run.lanes)\n";
    return exit_bad_input;
  }
  if (options.steps * options.lanes > most_lane_steps) {
    std::cerr << "--lanes " << options.lanes << " with --steps " << options.steps << ": at most "
              << most_lane_steps << " steps over all lanes (--lanes x --steps)\n";
    return exit_bad_input;
  }
  if (!options.params.empty() && options.component.empty()) {
    std::cerr << "--param needs --component: parameters belong to one component or algorithm\n";
    return exit_bad_input;
  }
  Registry registry;
  std::shared_ptr<PluginLibrary> library;
  try {
    library = registry.load(options.library);
  } catch (const PluginLoadError& e) {
    std::cerr << "LIBRARY " << options.library << ": " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "LIBRARY " << options.library << ": " << e.what() << "\n";
    return exit_bad_input;
  }

  if (library->components().empty() && library->algorithms().empty()) {
    std::printf("pois check-plugin: %s (%s) registers no components: nothing to check\n",
                library->name().c_str(), library->path().string().c_str());
    return exit_success;
  }
  std::vector<const ComponentInfo*> components;
  for (const auto& c : library->components())
    if (options.component.empty() || c.name == options.component) components.push_back(&c);
  std::vector<const AlgorithmInfo*> algorithms;
  for (const auto& a : library->algorithms())
    if (options.component.empty() || a.name == options.component) algorithms.push_back(&a);
  if (components.empty() && algorithms.empty()) {
    std::string names;
    for (const auto& c : library->components()) names += (names.empty() ? "" : ", ") + c.name;
    for (const auto& a : library->algorithms()) names += (names.empty() ? "" : ", ") + a.name;
    std::cerr << "--component " << options.component << ": " << library->path().string()
              << " has no such component or algorithm"
              << " (it has " + names + ")\n";
    return exit_bad_input;
  }
  if (!options.manifest.empty() && algorithms.empty()) {
    std::cerr << "--manifest " << options.manifest << ": gives the experiment of an algorithm; "
              << (options.component.empty() ? library->path().string() + " registers none"
                                            : options.component + " is not one")
              << "\n";
    return exit_bad_input;
  }

  conformance::CheckOptions check_options;
  check_options.steps = static_cast<std::size_t>(options.steps);
  check_options.lanes = static_cast<std::size_t>(options.lanes);
  check_options.seed = options.seed;
  check_options.allocations = conformance::interposed_allocation_counter();
  check_options.manifest = options.manifest;

  // Every selected one's --param values and experiment are checked before any check runs:
  // bad input is refused (exit 2), not reported as a failed check.
  std::vector<Params> component_params, algorithm_params;
  try {
    for (const ComponentInfo* c : components)
      component_params.push_back(given_params(c->name, c->schema, options.params));
    for (const AlgorithmInfo* a : algorithms) {
      algorithm_params.push_back(given_params(a->name, a->schema, options.params));
      if (!options.manifest.empty())
        (void)conformance::algorithm_experiment(*library, *a, options.manifest, options.seed);
    }
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";  // names the flag, or the manifest's file and line
    return exit_bad_input;
  }

  std::printf("pois check-plugin: %s (%s)\n", library->name().c_str(), library->path().string().c_str());
  std::size_t passes = 0, failures = 0, skips = 0;
  auto report = [&](const std::string& title, const std::function<conformance::CheckResults()>& checks) {
    std::printf("\n%s\n", title.c_str());
    std::fflush(stdout);
    conformance::CheckResults results;
    try {
      results = run_isolated(checks);
    } catch (const std::exception& e) {
      results.push_back(conformance::failed("checks ran", std::string("could not start: ") + e.what()));
    }
    for (const auto& r : results) {
      std::printf("  %s  %s: %s\n", outcome_text(r.outcome), r.check.c_str(), r.reason.c_str());
      (r.outcome == conformance::Outcome::pass   ? passes
       : r.outcome == conformance::Outcome::fail ? failures
                                                 : skips)++;
    }
    std::fflush(stdout);
  };
  for (std::size_t i = 0; i < components.size(); ++i) {
    const ComponentInfo& c = *components[i];
    report(c.name + " (" + std::string(kind_name(c.kind)) + ")",
           [&] { return conformance::check_component(*library, c, component_params[i], check_options); });
  }
  for (std::size_t i = 0; i < algorithms.size(); ++i) {
    const AlgorithmInfo& a = *algorithms[i];
    report(a.name + " (algorithm)",
           [&] { return conformance::check_algorithm(*library, a, algorithm_params[i], check_options); });
  }
  std::printf("\n%s: %zu passed, %zu failed, %zu skipped\n",
              count(passes + failures + skips, "check").c_str(), passes, failures, skips);
  return failures ? exit_failure : exit_success;
}

}  // namespace pois::app
