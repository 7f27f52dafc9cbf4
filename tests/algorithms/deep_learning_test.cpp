// A short deep A-POIS run on the Box2D cart-pole through the whole stack (manifest,
// plugins, sampler, run loop): the mean return must rise clearly within 8 iterations.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "manifest/document.hpp"
#include "manifest/resolve.hpp"
#include "registry/registry.hpp"
#include "run/experiment.hpp"
#include "run/run_loop.hpp"

namespace {

namespace fs = std::filesystem;

class Recorder final : public pois::RunObserver {
 public:
  void on_iteration(const pois::IterationRecord& r) override {
    returns.push_back(r.return_mean);
    if (std::getenv("POIS_TEST_VERBOSE"))
      std::printf(
          "%2zu return %8.2f bound %.3f -> %.3f d2 %.4f offline %d evals %d sample %.2fs offline %.2fs\n",
          r.iteration, r.return_mean, r.report.bound_start, r.report.bound, r.report.divergence,
          r.report.offline_iterations, r.report.evaluations, r.sample_s, r.optimize_s);
  }
  std::vector<double> returns;
};

std::vector<double> run(const std::string& manifest, const std::string& name) {
  auto doc = pois::ManifestDocument::parse_string(manifest, name + ".toml", ".");
  pois::Registry registry(pois::plugin_directories(doc));
  const pois::ResolvedManifest resolved = pois::resolve_manifest(doc, registry);
  pois::Experiment experiment(resolved);
  const fs::path dir = fs::temp_directory_path() / ("pois-deep-" + name + "-" + std::to_string(::getpid()));
  Recorder recorder;
  const pois::RunOutcome outcome = pois::run_experiment(experiment, dir, &recorder);
  fs::remove_all(dir);
  EXPECT_EQ(outcome.status, "complete") << outcome.error;
  return recorder.returns;
}

const char* run_table = R"(
[run]
seed = 2
iterations = 8
episodes = 30
horizon = 200
threads = 2

[environment]
plugin = "box2d"
component = "cartpole"
)";

// The first iteration is the initial network; the best of the last three must be far
// above it (the initial returns are a few hundred at most on H = 200, the ceiling 2000).
void expect_clear_improvement(const std::vector<double>& r) {
  ASSERT_EQ(r.size(), 8u);
  const double late = *std::max_element(r.end() - 3, r.end());
  EXPECT_GT(late, 1.5 * r.front() + 100.0) << "first " << r.front() << ", best of the last three " << late;
}

TEST(DeepLearning, APoisWithAnMlpPolicyImprovesOnBox2dCartPole) {
  const std::string m = std::string(run_table) + R"(
[algorithm]
name = "a-pois"
delta = 0.99
max_offline_iterations = 20

[policy]
plugin = "gaussian"
component = "mlp-policy"
hidden = [100, 50, 25]
)";
  expect_clear_improvement(run(m, "apois"));
}

// Through the plugins (guarded components, the hyperpolicy factory): the controller's
// groups and the hyperpolicy's marginals reach N-POIS; undeclared groupings are refused.
TEST(DeepLearning, NPoisBuildsItsGroupsFromThePluginComponents) {
  const auto build = [](const std::string& controller, const std::string& grouping) {
    const std::string m = std::string(run_table) + "[algorithm]\nname = \"n-pois\"\ngrouping = \"" +
                          grouping + "\"\n\n[policy]\nplugin = \"gaussian\"\ncomponent = \"" + controller +
                          "\"\n";
    auto doc = pois::ManifestDocument::parse_string(m, "npois.toml", ".");
    pois::Registry registry(pois::plugin_directories(doc));
    const pois::ResolvedManifest resolved = pois::resolve_manifest(doc, registry);
    pois::Experiment experiment(resolved);
    return experiment.algorithm().parameters().size();
  };
  EXPECT_EQ(build("mlp-controller", "neuron"), 2 * 6851);
  EXPECT_EQ(build("mlp-controller", "layer"), 2 * 6851);
  try {
    build("linear-controller", "neuron");
    ADD_FAILURE() << "accepted";
  } catch (const pois::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no grouping \"neuron\""), std::string::npos) << e.what();
  }
}

// (N-POIS with a 100-50-25 controller does not improve clearly within 8 such short
// iterations: see docs/results.md. Its own tests are in n_pois_test.cpp.)

}  // namespace
