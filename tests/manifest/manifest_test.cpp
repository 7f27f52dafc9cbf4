// Every refusal class of the manifest, each with the line and column it names.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>

#include "core/errors.hpp"
#include "manifest/document.hpp"
#include "manifest/resolve.hpp"
#include "run/experiment.hpp"

namespace fs = std::filesystem;
using namespace pois;

namespace {

const std::string plugin_dir = POIS_TEST_PLUGIN_DIR;

std::string base_manifest() {
  return "[run]\n"
         "seed = 3\n"
         "iterations = 2\n"
         "episodes = 4\n"
         "horizon = 5\n"
         "\n"
         "[plugins]\n"
         "paths = [\"" +
         plugin_dir +
         "\"]\n"
         "\n"
         "[algorithm]\n"
         "name = \"p-pois\"\n"
         "delta = 0.4\n"
         "\n"
         "[environment]\n"
         "plugin = \"testkit\"\n"
         "component = \"walk\"\n"
         "start = 0.5\n"
         "\n"
         "[policy]\n"
         "plugin = \"gaussian\"\n"
         "component = \"linear-controller\"\n";
}

// 1-based line of the first line containing `needle`.
int line_of(const std::string& text, const std::string& needle) {
  std::size_t pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  std::size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

class ManifestTest : public ::testing::Test {
 protected:
  fs::path write(const std::string& text) {
    path_ = fs::temp_directory_path() / ("pois-manifest-test-" + std::to_string(::getpid()) + ".toml");
    std::ofstream(path_) << text;
    return path_;
  }
  void TearDown() override { fs::remove(path_); }

  // Parses, overrides, resolves and builds; returns the InputError, or fails.
  InputError refusal(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
      build(text, overrides);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "manifest was accepted:\n" << text;
    return InputError({}, "");
  }
  void build(const std::string& text, const std::vector<std::string>& overrides = {}) {
    auto doc = ManifestDocument::parse_file(write(text));
    for (const auto& o : overrides) doc.apply_override(o);
    registry_ = std::make_unique<Registry>(plugin_directories(doc));
    resolved_ = std::make_unique<ResolvedManifest>(resolve_manifest(doc, *registry_));
    experiment_ = std::make_unique<Experiment>(*resolved_);
  }
  void expect_at(const InputError& e, int line, const std::string& fragment) {
    EXPECT_EQ(e.where().file, path_.string()) << e.what();
    EXPECT_EQ(e.where().line, static_cast<std::uint32_t>(line)) << e.what();
    EXPECT_GT(e.where().column, 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    const std::string prefix = path_.string() + ":" + std::to_string(line) + ":";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }

  fs::path path_;
  std::unique_ptr<Registry> registry_;
  std::unique_ptr<ResolvedManifest> resolved_;
  std::unique_ptr<Experiment> experiment_;
};

}  // namespace

TEST_F(ManifestTest, AcceptsTheBaseManifestAndFillsDefaults) {
  build(base_manifest());
  EXPECT_EQ(resolved_->run.seed, 3u);
  EXPECT_EQ(resolved_->run.episodes, 4);
  EXPECT_EQ(resolved_->run.gamma, 1.0);  // default
  EXPECT_EQ(resolved_->algorithm->name, "p-pois");
  EXPECT_EQ(resolved_->algorithm_settings.real("delta"), 0.4);
  const auto* env = resolved_->find("environment");
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->params.real("start"), 0.5);
  EXPECT_EQ(env->params.real("limit"), 10.0);  // default
  const auto* step = resolved_->find("step");
  ASSERT_NE(step, nullptr);
  EXPECT_TRUE(step->defaulted);
  EXPECT_EQ(step->component, "parabolic");
}

TEST_F(ManifestTest, ResolvedCopyReadsBackToTheSameRun) {
  build(base_manifest(), {"run.seed=11"});
  const std::string copy = to_toml(*resolved_);
  auto doc = ManifestDocument::parse_string(copy, "copy.toml", ".");
  Registry reg(plugin_directories(doc));
  ResolvedManifest again = resolve_manifest(doc, reg);
  const std::string again_text = to_toml(again);
  EXPECT_EQ(again_text.substr(again_text.find('\n')), copy.substr(copy.find('\n')));
  EXPECT_EQ(again.run.seed, 11u);
  EXPECT_NE(copy.find("delta = 0.4\n"), std::string::npos) << copy;
}

TEST_F(ManifestTest, RefusesTomlSyntaxErrorsWithTheirPosition) {
  std::string text = replace(base_manifest(), "delta = 0.4", "delta = = 0.4");
  expect_at(refusal(text), line_of(text, "delta = ="), "");
}

TEST_F(ManifestTest, RefusesUnknownKeysAtEveryLevel) {
  std::string top = base_manifest() + "\n[extra]\nx = 1\n";
  expect_at(refusal(top), line_of(top, "[extra]"), "unknown table [extra]");
  std::string run = replace(base_manifest(), "seed = 3", "sed = 3");
  expect_at(refusal(run), line_of(run, "sed = 3"), "unknown key \"sed\" in [run]");
  std::string alg = replace(base_manifest(), "delta = 0.4", "deltaa = 0.4");
  expect_at(refusal(alg), line_of(alg, "deltaa"), "unknown key \"deltaa\" in [algorithm]");
  std::string param = replace(base_manifest(), "start = 0.5", "stat = 0.5");
  auto e = refusal(param);
  expect_at(e, line_of(param, "stat = 0.5"), "unknown key \"stat\" in [environment]");
  EXPECT_NE(std::string(e.what()).find("limit, start"), std::string::npos) << e.what();
  std::string plugins = replace(base_manifest(), "paths = [", "path = [");
  expect_at(refusal(plugins), line_of(plugins, "path = ["), "unknown key \"path\" in [plugins]");
}

TEST_F(ManifestTest, RefusesWrongTypes) {
  std::string t = replace(base_manifest(), "seed = 3", "seed = \"three\"");
  expect_at(refusal(t), line_of(t, "seed = "), "\"run.seed\" expects an integer, got a string");
  std::string p = replace(base_manifest(), "start = 0.5", "start = true");
  expect_at(refusal(p), line_of(p, "start = true"), "expects a real, got a boolean");
  std::string tbl =
      "plugins = 1\n" + replace(base_manifest(), "[plugins]\npaths = [\"" + plugin_dir + "\"]", "");
  expect_at(refusal(tbl), line_of(tbl, "plugins = 1"),
            "\"plugins\" must be a table ([plugins]), got an integer");
}

TEST_F(ManifestTest, RefusesValuesOutOfRange) {
  std::string g = replace(base_manifest(), "horizon = 5", "horizon = 5\ngamma = 1.5");
  expect_at(refusal(g), line_of(g, "gamma"), "must be in [0, 1], got 1.5");
  std::string d = replace(base_manifest(), "delta = 0.4", "delta = 1.0");
  expect_at(refusal(d), line_of(d, "delta"), "\"algorithm.delta\" must be in (0, 1), got 1");
  std::string s = replace(base_manifest(), "start = 0.5", "start = 7");
  expect_at(refusal(s), line_of(s, "start = 7"), "must be in [-5, 5], got 7");
  std::string c = replace(base_manifest(), "delta = 0.4", "bound = \"max-d3\"");
  expect_at(refusal(c), line_of(c, "bound"), "must be one of \"J\"");
}

TEST_F(ManifestTest, RefusesAMissingPluginLibrary) {
  std::string t = replace(base_manifest(), "plugin = \"testkit\"", "plugin = \"nosuchplugin\"");
  auto e = refusal(t);
  expect_at(e, line_of(t, "nosuchplugin"), "no plugin library \"nosuchplugin\"");
  EXPECT_NE(std::string(e.what()).find(plugin_dir), std::string::npos) << e.what();
  std::string p = replace(base_manifest(), "plugin = \"testkit\"", "plugin = \"./missing/pois-x.so\"");
  expect_at(refusal(p), line_of(p, "missing/pois-x.so"), "does not exist");
}

TEST_F(ManifestTest, RefusesAnUnknownComponent) {
  std::string t = replace(base_manifest(), "component = \"walk\"", "component = \"run\"");
  auto e = refusal(t);
  expect_at(e, line_of(t, "component = \"run\""), "plugin \"testkit\" has no component \"run\"");
  EXPECT_NE(std::string(e.what()).find("walk"), std::string::npos) << e.what();
}

TEST_F(ManifestTest, RefusesAnAbiMismatchAndAForeignLibrary) {
  std::string t = replace(base_manifest(), "plugin = \"testkit\"", "plugin = \"otherabi\"");
  expect_at(refusal(t), line_of(t, "otherabi"), "ABI mismatch");
  std::string f = replace(base_manifest(), "plugin = \"testkit\"", "plugin = \"foreign\"");
  expect_at(refusal(f), line_of(f, "foreign"), "not a pois plugin");
}

TEST_F(ManifestTest, RefusesAComponentOfTheWrongKind) {
  std::string t = replace(base_manifest(), "plugin = \"gaussian\"\ncomponent = \"linear-controller\"",
                          "plugin = \"testkit\"\ncomponent = \"walk\"");
  expect_at(refusal(t), line_of(t, "[policy]") + 2,
            "\"testkit/walk\" is an environment; [policy] of p-pois takes a controller");
}

TEST_F(ManifestTest, RefusesMissingTablesAndKeys) {
  std::string t =
      replace(base_manifest(), "[policy]\nplugin = \"gaussian\"\ncomponent = \"linear-controller\"\n", "");
  expect_at(refusal(t), line_of(t, "[algorithm]"), "p-pois needs a [policy] table");
  std::string n = replace(base_manifest(), "component = \"linear-controller\"\n", "");
  expect_at(refusal(n), line_of(n, "[policy]"), "[policy] needs \"component\"");
  std::string a = replace(base_manifest(), "name = \"p-pois\"", "name = \"q-pois\"");
  expect_at(refusal(a), line_of(a, "q-pois"), "unknown algorithm \"q-pois\"");
}

TEST_F(ManifestTest, RefusesWhatAFactoryRefusesAtItsTable) {
  std::string t = replace(base_manifest(), "plugin = \"gaussian\"\ncomponent = \"linear-controller\"",
                          "plugin = \"testkit\"\ncomponent = \"refusing-controller\"");
  expect_at(refusal(t), line_of(t, "[policy]"), "refuses to be built");
}

TEST_F(ManifestTest, RefusesADivergenceOfAnotherOrderForTheD2Bound) {
  std::string t = base_manifest() + "\n[divergence]\nplugin = \"gaussian\"\ncomponent = \"kl\"\n";
  auto e = refusal(t);
  EXPECT_EQ(e.where().file, path_.string()) << e.what();
  EXPECT_GT(e.where().line, 0u) << e.what();
}

TEST_F(ManifestTest, OverridesReplaceAndAddValues) {
  build(base_manifest(), {"run.seed=42", "algorithm.delta=0.2", "environment.limit=3", "step.component=fixed",
                          "step.plugin=linesearch", "step.step_size=0.5"});
  EXPECT_EQ(resolved_->run.seed, 42u);
  EXPECT_EQ(resolved_->algorithm_settings.real("delta"), 0.2);
  EXPECT_EQ(resolved_->find("environment")->params.real("limit"), 3.0);
  EXPECT_EQ(resolved_->find("step")->component, "fixed");
  EXPECT_EQ(resolved_->find("step")->params.real("step_size"), 0.5);
}

TEST_F(ManifestTest, OverrideErrorsNameTheFlag) {
  auto e = refusal(base_manifest(), {"run.seed=abc"});
  EXPECT_EQ(e.where().file, "--set run.seed=abc");
  EXPECT_NE(std::string(e.what()).find("expects an integer, got a string"), std::string::npos) << e.what();
  auto r = refusal(base_manifest(), {"algorithm.delta=2"});
  EXPECT_EQ(r.where().file, "--set algorithm.delta=2");
  EXPECT_NE(std::string(r.what()).find("must be in (0, 1)"), std::string::npos) << r.what();
  auto u = refusal(base_manifest(), {"run.sed=1"});
  EXPECT_EQ(u.where().file, "--set run.sed=1");
  auto bad = refusal(base_manifest(), {"run.seed"});
  EXPECT_NE(std::string(bad.what()).find("expected --set key.path=value"), std::string::npos) << bad.what();
  auto tbl = refusal(base_manifest(), {"run=3"});
  EXPECT_NE(std::string(tbl.what()).find("is a table"), std::string::npos) << tbl.what();
  auto val = refusal(base_manifest(), {"run.seed=[1,"});
  EXPECT_NE(std::string(val.what()).find("not a valid TOML value"), std::string::npos) << val.what();
}

TEST_F(ManifestTest, RefusesWhatAFactoryRefusesAtTheKeyItNames) {
  std::string t =
      base_manifest() + "\n[divergence]\nplugin = \"gaussian\"\ncomponent = \"renyi\"\nalpha = 1.0\n";
  auto e = refusal(t);
  expect_at(e, line_of(t, "alpha = 1.0"), "\"divergence.alpha\" must not be 1");
  EXPECT_EQ(e.where().column, 9u) << e.what();  // the value, not the key or the table
  EXPECT_NE(std::string(e.what()).find("(gaussian/renyi)"), std::string::npos) << e.what();
}

TEST_F(ManifestTest, RefusesADerivedOverflowAtTheAlgorithmKey) {
  std::string t = replace(base_manifest(), "delta = 0.4", "delta = 1e-320");
  auto e = refusal(t);
  expect_at(e, line_of(t, "delta = 1e-320"), "\"algorithm.delta\" makes the penalty weight");
  auto o = refusal(base_manifest(), {"algorithm.delta=1e-320"});
  EXPECT_EQ(o.where().file, "--set algorithm.delta=1e-320") << o.what();
}

TEST_F(ManifestTest, RefusesNonFiniteValuesAtTheirPosition) {
  std::string t = replace(base_manifest(), "start = 0.5", "start = inf");
  expect_at(refusal(t), line_of(t, "start = inf"), "\"environment.start\" must be finite, got inf");
  auto o = refusal(base_manifest(), {"hyperpolicy.initial_std=nan"});
  EXPECT_EQ(o.where().file, "--set hyperpolicy.initial_std=nan") << o.what();
}

TEST_F(ManifestTest, AlgorithmRefusalsNameTheAlgorithmOnce) {
  std::string t =
      base_manifest() + "\n[divergence]\nplugin = \"gaussian\"\ncomponent = \"renyi\"\nalpha = 1e-320\n";
  auto e = refusal(t);
  expect_at(e, line_of(t, "[algorithm]"), "p-pois: bound 'max-d2' needs a Renyi divergence of order 2");
  EXPECT_NE(std::string(e.what()).find("has order 1e-320"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).find("p-pois: p-pois"), std::string::npos) << e.what();
}

TEST_F(ManifestTest, TheResultsTextLeavesOutOnlyWhatDoesNotChangeResults) {
  build(base_manifest());
  const std::string base = results_toml(*resolved_);
  EXPECT_EQ(base.find("threads"), std::string::npos) << base;
  EXPECT_EQ(base.find("# Resolved"), std::string::npos) << base;
  build(base_manifest(), {"run.threads=2", "run.lanes=3", "run.iterations=9", "run.checkpoint_every=1",
                          "run.output=\"elsewhere\""});
  EXPECT_EQ(results_toml(*resolved_), base);
  build(base_manifest(), {"run.episodes=5"});
  EXPECT_NE(results_toml(*resolved_), base);
  build(base_manifest(), {"run.seed=4"});
  EXPECT_NE(results_toml(*resolved_), base);
}
