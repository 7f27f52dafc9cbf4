// Algorithms: construction over the declared settings, updates reproducible (twice, on 1,
// 2 and 3 threads, across state()/restore()), finite reports, and a batch with a
// non-finite episode either survived with finite parameters or reported at update(), the
// iteration and the episode. Every instance is a fresh Experiment over the same resolved
// manifest, so each has its own components; every update goes through the host's guard
// and the run loop's update_iteration(), as in a run.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

#include <toml++/toml.h>

#include "conformance/check_algorithm.hpp"
#include "conformance/checks.hpp"
#include "core/errors.hpp"
#include "manifest/document.hpp"
#include "registry/registry.hpp"
#include "run/experiment.hpp"
#include "run/progress_table.hpp"
#include "run/run_loop.hpp"

namespace pois::conformance {

namespace {

namespace fs = std::filesystem;

// Where no slot default says which component to use, the gaussian plugin's of the kind:
// the linear one first, the MLP one when the algorithm refuses the linear one (N-POIS's
// default grouping is by neuron).
const std::vector<const char*>& fallback_components(Kind kind) {
  static const std::vector<const char*> policies = {"linear-policy", "mlp-policy"};
  static const std::vector<const char*> controllers = {"linear-controller", "mlp-controller"};
  static const std::vector<const char*> none;
  return kind == Kind::action_policy ? policies : kind == Kind::controller ? controllers : none;
}
constexpr std::size_t fallback_choices = 2;

std::string quoted(const std::string& text) {
  std::ostringstream os;
  os << toml::value<std::string>(text);
  return os.str();
}

// One update: what it moved the algorithm to, what it reported, and the state after it.
struct Update {
  Eigen::VectorXd parameters, state;
  IterationReport report;
};

std::unique_ptr<Experiment> instance(const ResolvedManifest& base, std::int64_t threads) {
  ResolvedManifest m = base;
  m.run.threads = threads;
  return std::make_unique<Experiment>(m);
}

// The run loop's update of `batch` as iteration `iteration`, and what it left.
Update update(Experiment& e, const Batch& batch, std::size_t iteration) {
  e.batch() = batch;
  Update u;
  u.report = update_iteration(e, nullptr, iteration);
  u.parameters = e.algorithm().parameters();
  u.state = e.algorithm().state();
  return u;
}

std::vector<Update> updates(Experiment& e, const std::vector<Batch>& batches) {
  std::vector<Update> out;
  for (std::size_t i = 0; i < batches.size(); ++i) out.push_back(update(e, batches[i], i + 1));
  return out;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// "parameters[3]: 0.25 vs 0.2500000001", or empty when the two are the same bits.
std::string vector_difference(const std::string& what, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size())
    return what + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " values";
  for (Eigen::Index j = 0; j < a.size(); ++j)
    if (!same_bits(a(j), b(j)))
      return what + "[" + std::to_string(j) + "]: " + format_real(a(j)) + " vs " + format_real(b(j));
  return {};
}

Eigen::VectorXd as_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// The first difference between two updates, in parameters, every report field (by its
// progress.csv name) and state(); empty when bit for bit the same.
std::string difference(const Update& a, const Update& b) {
  if (auto d = vector_difference("parameters", a.parameters, b.parameters); !d.empty()) return d;
  for (const auto& c : progress_table()) {
    if (const auto* real = std::get_if<double IterationReport::*>(&c.field)) {
      if (!same_bits(a.report.**real, b.report.**real))
        return std::string(c.name) + ": " + format_real(a.report.**real) + " vs " +
               format_real(b.report.**real);
    } else if (const auto* count = std::get_if<int IterationReport::*>(&c.field)) {
      if (a.report.**count != b.report.**count)
        return std::string(c.name) + ": " + std::to_string(a.report.**count) + " vs " +
               std::to_string(b.report.**count);
    }
  }
  if (auto d = vector_difference("columns", as_vector(a.report.columns), as_vector(b.report.columns));
      !d.empty())
    return d;
  if (auto d = vector_difference("log_weights", a.report.log_weights, b.report.log_weights); !d.empty())
    return d;
  if (a.report.events != b.report.events) return "the events differ";
  return vector_difference("state()", a.state, b.state);
}

// The first difference of two update sequences, naming the update.
std::string sequence_difference(const std::vector<Update>& a, const std::vector<Update>& b) {
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    if (auto d = difference(a[i], b[i]); !d.empty()) return "update " + std::to_string(i + 1) + ", " + d;
  return {};
}

// What is not finite where it must be: report fields inf (NaN says "not computed"),
// columns beyond the declared ones, parameters not finite. The one exception is d_2 =
// exp(D_2) overflowing to +inf from a finite D_2 (N-POIS's largest group's), which the run
// log reports as such.
std::string infinite_values(const Update& u, const std::vector<ReportColumn>& declared) {
  for (const auto& c : progress_table())
    if (const auto* real = std::get_if<double IterationReport::*>(&c.field))
      if (std::isinf(u.report.**real) && !(*real == &IterationReport::divergence && u.report.**real > 0))
        return std::string(c.name) + " = " + format_real(u.report.**real);
  if (u.report.columns.size() > declared.size())
    return std::to_string(u.report.columns.size()) + " columns reported, " + std::to_string(declared.size()) +
           " declared";
  for (std::size_t k = 0; k < u.report.columns.size(); ++k)
    if (std::isinf(u.report.columns[k])) return declared[k].name + " = " + format_real(u.report.columns[k]);
  for (Eigen::Index j = 0; j < u.parameters.size(); ++j)
    if (!std::isfinite(u.parameters(j)))
      return "parameters[" + std::to_string(j) + "] = " + format_real(u.parameters(j));
  return {};
}

// The batch with episode k's rewards (where it holds steps) and returns NaN: what an
// overflowing task would give.
Batch with_nan_episode(Batch batch, std::size_t k) {
  const double nan = std::nan("");
  if (static_cast<std::size_t>(batch.rewards.size()) == batch.timesteps())
    batch.rewards
        .segment(static_cast<Eigen::Index>(batch.offsets[k]), static_cast<Eigen::Index>(batch.length(k)))
        .setConstant(nan);
  batch.returns(static_cast<Eigen::Index>(k)) = nan;
  batch.undiscounted_returns(static_cast<Eigen::Index>(k)) = nan;
  return batch;
}

const char* const defaults_check = "defaults construct";
const char* const experiment_check = "experiment builds";

}  // namespace

ResolvedManifest algorithm_experiment(const PluginLibrary& library, const AlgorithmInfo& algorithm,
                                      const fs::path& manifest, std::uint64_t seed, std::size_t fallback) {
  const fs::path directory = library.path().parent_path();
  std::vector<fs::path> first = {directory};
  if (!manifest.empty()) {
    ManifestDocument doc = ManifestDocument::parse_file(manifest);
    doc.apply_override("algorithm.name=" + quoted(algorithm.name));
    doc.apply_override("algorithm.plugin=" + quoted(library.path().string()));
    for (const auto& d : plugin_directories(doc)) first.push_back(d);
    Registry registry(first);
    return resolve_manifest(doc, registry);
  }
  toml::table root;
  // Small enough for a fast check, with an even episode count (antithetic pairs).
  root.insert("run", toml::table{{"seed", static_cast<std::int64_t>(seed)},
                                 {"iterations", 3},
                                 {"episodes", 10},
                                 {"horizon", 25},
                                 {"gamma", 0.99},
                                 {"threads", 1},
                                 {"lanes", 4},
                                 {"checkpoint_every", 0}});
  root.insert("algorithm", toml::table{{"name", algorithm.name}, {"plugin", library.path().string()}});
  root.insert("environment", toml::table{{"plugin", "analytic"}, {"component", "cartpole-classic"}});
  for (const SlotInfo& slot : algorithm.slots) {
    if (!slot.default_plugin.empty()) continue;
    const char* component = nullptr;
    for (Kind kind : slot.kinds)
      if (const auto& names = fallback_components(kind); !component && !names.empty())
        component = names[std::min(fallback, names.size() - 1)];
    if (!component)
      throw InputError({"--manifest", 0, 0}, "[" + slot.name + "] of " + algorithm.name +
                                                 " has no default component: give an experiment with "
                                                 "--manifest FILE");
    root.insert(slot.name, toml::table{{"plugin", "gaussian"}, {"component", component}});
  }
  std::ostringstream text;
  text << root;
  const ManifestDocument doc = ManifestDocument::parse_string(
      text.str(), "<check-plugin experiment of " + algorithm.name + ">", directory);
  Registry registry(first);
  return resolve_manifest(doc, registry);
}

CheckResults check_algorithm(const PluginLibrary& library, const AlgorithmInfo& algorithm,
                             const Params& given, const CheckOptions& options) {
  CheckResults out;
  // The experiment, and an instance of it whose components the construction check uses.
  ResolvedManifest base;
  std::unique_ptr<Experiment> probe;
  Params explicit_settings;
  std::string first_refusal;
  const bool has_fallback = options.manifest.empty() &&
                            std::any_of(algorithm.slots.begin(), algorithm.slots.end(),
                                        [](const SlotInfo& slot) { return slot.default_plugin.empty(); });
  for (std::size_t fallback = 0; !probe; ++fallback) {
    try {
      base = algorithm_experiment(library, algorithm, options.manifest, options.seed, fallback);
    } catch (const InputError& e) {
      // No slot default to build the small experiment from: the user's manifest must say.
      if (e.where().file == "--manifest")
        out.push_back({experiment_check, Outcome::skip, e.message() + "; the other checks are skipped"});
      else
        out.push_back(failed(experiment_check, e.what()));
      return out;
    } catch (const std::exception& e) {
      out.push_back(failed(experiment_check, e.what()));
      return out;
    }
    // The manifest's settings count as given: a setting without a default may come from there.
    explicit_settings = given;
    for (const auto& [key, where] : base.algorithm_keys)
      if (!given.contains(key) && base.algorithm_settings.contains(key))
        explicit_settings.set(key, base.algorithm_settings.values().find(key)->second);
    for (const auto& [name, value] : given.values()) base.algorithm_settings.set(name, value);
    try {
      probe = instance(base, 1);
    } catch (const std::exception& e) {
      if (first_refusal.empty()) first_refusal = e.what();
      if (!has_fallback || fallback + 1 == fallback_choices) {
        out.push_back(failed(defaults_check, "the experiment refused: " + first_refusal));
        return out;
      }
    }
  }
  std::string parts;
  for (const auto& c : base.components)
    parts += (parts.empty() ? "" : ", ") + c.slot + " " + c.library->name() + "/" + c.info->name;
  out.push_back(passed(experiment_check, parts + "; " + std::to_string(base.run.episodes) +
                                             " episodes of at most " + std::to_string(base.run.horizon) +
                                             " steps"));
  const std::string origin = base.algorithm_library->name() + "/" + algorithm.name;
  auto construct_problem = [&](const Params& settings) -> std::string {
    try {
      base.algorithm_library->create_algorithm(*base.algorithm, settings, probe->components());
      return {};
    } catch (const ComponentError& e) {
      return e.message();
    } catch (const std::exception& e) {
      return e.what();
    }
  };
  bool usable = false;
  const CheckResults construction = check_construction(
      algorithm.name, algorithm.schema, base.algorithm_settings, explicit_settings, construct_problem, usable,
      options.manifest.empty() ? "the given --param values"
                               : "the settings of " + options.manifest.string() + " and --param");
  out.insert(out.end(), construction.begin(), construction.end());
  if (!usable) return out;
  probe.reset();

  // Two batches as a run collects them: the first at the initial parameters, the second
  // at the parameters the first update moved to.
  std::vector<Batch> batches;
  std::vector<Update> reference;
  bool have_reference = false;
  guarded_check(out, "same batch, same update (twice)", [&] {
    auto e = instance(base, 1);
    for (std::uint64_t it = 0; it < 2; ++it) {
      e->sampler().collect(it, e->algorithm().parameters(), e->batch());
      batches.push_back(e->batch());
      reference.push_back(update(*e, batches.back(), it + 1));
    }
    have_reference = true;
    auto again = instance(base, 1);
    if (auto d = sequence_difference(reference, updates(*again, batches)); !d.empty())
      out.push_back(failed("same batch, same update (twice)", "a fresh instance differs: " + d));
    else
      out.push_back(
          passed("same batch, same update (twice)",
                 "two fresh instances agree bit for bit over 2 updates (parameters, report, state())"));
  });
  if (!have_reference) return out;

  guarded_check(out, "the same update on 1, 2 and 3 threads", [&] {
    for (std::int64_t threads : {2, 3}) {
      auto e = instance(base, threads);
      if (auto d = sequence_difference(reference, updates(*e, batches)); !d.empty()) {
        out.push_back(failed("the same update on 1, 2 and 3 threads",
                             std::to_string(threads) + " threads differ from 1: " + d));
        return;
      }
    }
    out.push_back(passed("the same update on 1, 2 and 3 threads",
                         "2 updates bit for bit the same (parameters, report, state())"));
  });

  guarded_check(out, "state() and restore() round-trip", [&] {
    const char* check = "state() and restore() round-trip";
    // As a resume does: a fresh instance, set_parameters() then restore().
    auto e = instance(base, 1);
    e->algorithm().set_parameters(reference[0].parameters);
    e->algorithm().restore(reference[0].state);
    if (auto d = vector_difference("state()", e->algorithm().state(), reference[0].state); !d.empty()) {
      out.push_back(failed(check, "state() after restore() is not the state restored: " + d));
      return;
    }
    if (auto d = difference(update(*e, batches[1], 2), reference[1]); !d.empty()) {
      out.push_back(failed(check, "the update after restore() differs from the uninterrupted one: " + d));
      return;
    }
    // The run loop reports a checkpoint that does not fit as such only on this exception.
    Eigen::VectorXd longer(reference[0].state.size() + 1);
    longer << reference[0].state, 0.0;
    try {
      e->algorithm().restore(longer);
      out.push_back(failed(check, "restore() accepted a state of " + std::to_string(longer.size()) +
                                      " values (state() has " + std::to_string(reference[0].state.size()) +
                                      "); it must throw std::invalid_argument"));
      return;
    } catch (const std::invalid_argument&) {
    }
    out.push_back(passed(check, "restore(state()) of " + std::to_string(reference[0].state.size()) +
                                    " values: the same state() and the same next update; a longer state "
                                    "refused"));
  });

  {
    const char* check = "finite reports and parameters";
    std::string problem;
    for (std::size_t i = 0; i < reference.size() && problem.empty(); ++i)
      if (auto p = infinite_values(reference[i], algorithm.columns); !p.empty())
        problem = "update " + std::to_string(i + 1) + ": " + p;
    if (!problem.empty())
      out.push_back(failed(check, problem));
    else {
      bool overflowed = false;
      for (const auto& u : reference) overflowed = overflowed || std::isinf(u.report.divergence);
      out.push_back(passed(check, "2 updates: report fields and " + std::to_string(algorithm.columns.size()) +
                                      " own columns finite or NaN, parameters finite" +
                                      (overflowed ? " (divergence +inf: d_2 overflowed)" : "")));
    }
  }

  guarded_check(out, "a non-finite episode survived or reported", [&] {
    const char* check = "a non-finite episode survived or reported";
    const std::size_t k = batches[0].episodes() / 2;
    const std::string episode = "episode " + std::to_string(k);
    auto e = instance(base, 1);
    try {
      const Update u = update(*e, with_nan_episode(batches[0], k), 1);
      if (auto p = infinite_values(u, algorithm.columns); !p.empty())
        out.push_back(failed(check, "the update took " + episode +
                                        "'s NaN return without an exception and left " + p +
                                        " (roll back, or throw pois::EpisodeError)"));
      else
        out.push_back(passed(check, "NaN return of " + episode + ": finite parameters and report (" +
                                        std::to_string(u.report.rollbacks) + " rollbacks)"));
    } catch (const ComponentError& error) {
      const std::string context = "iteration 1 (update)";
      // The algorithm's own error names update(); one of its components' (a critic fed
      // the NaN) names that component and its method, inside the same update.
      bool component = false;
      for (const auto& c : base.components)
        component = component || error.origin() == c.library->name() + "/" + c.info->name;
      std::string wrong;
      if (error.origin() != origin && !component)
        wrong = "names " + error.origin() + ", neither " + origin + " nor one of its components";
      else if (error.origin() == origin && error.method() != "update")
        wrong = "names method " + error.method() + "(), not update()";
      else if (error.method().empty())
        wrong = "names no method";
      else if (error.context().find(context) == std::string::npos)
        wrong = "lacks \"" + context + "\"";
      else if (const auto at = error.context().find("episode ");
               at != std::string::npos && error.context().substr(at) != episode)
        wrong = "names " + error.context().substr(at) + ", not " + episode;
      if (!wrong.empty())
        out.push_back(failed(check, "the error " + wrong + ": " + error.what()));
      else
        out.push_back(passed(check, "NaN return of " + episode + " reported as: " + error.what()));
    } catch (const std::exception& error) {
      out.push_back(failed(check, std::string("an exception passed the host's guard: ") + error.what()));
    }
  });
  return out;
}

}  // namespace pois::conformance
