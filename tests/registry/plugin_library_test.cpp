#include <dlfcn.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <pois/version.hpp>
#include <vector>

#include <pois/value_function_fit.hpp>
#include "core/errors.hpp"
#include "registry/guarded.hpp"
#include "registry/plugin_library.hpp"
#include "registry/registry.hpp"
#include "run/experiment.hpp"
#include "run/run_loop.hpp"

namespace fs = std::filesystem;
using namespace pois;

namespace {

const fs::path dir = POIS_TEST_PLUGIN_DIR;
const fs::path testkit = dir / "pois-testkit.so";

bool is_loaded(const fs::path& p) {
  void* h = dlopen(p.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (h) dlclose(h);
  return h != nullptr;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(PluginLibrary, LoadsAGoodPluginAndReadsItsComponents) {
  auto lib = PluginLibrary::load(testkit);
  EXPECT_EQ(lib->name(), "testkit");
  ASSERT_NE(lib->find("walk"), nullptr);
  EXPECT_EQ(lib->find("walk")->kind, Kind::environment);
  ASSERT_NE(lib->find("gain-controller"), nullptr);
  EXPECT_EQ(lib->find("gain-controller")->kind, Kind::controller);
  ASSERT_NE(lib->find("mean-value"), nullptr);
  EXPECT_EQ(lib->find("mean-value")->kind, Kind::value_function);
  const ParamSpec* start = lib->find("walk")->schema.find("start");
  ASSERT_NE(start, nullptr);
  EXPECT_EQ(start->type, ParamType::real);
  EXPECT_EQ(std::get<double>(*start->default_value), 1.0);
  EXPECT_EQ(lib->find("no-such"), nullptr);
}

TEST(PluginLibrary, ListsComponentsWithoutLoading) {
  ASSERT_FALSE(is_loaded(testkit));
  auto listed = PluginLibrary::list_without_loading(testkit);
  EXPECT_FALSE(is_loaded(testkit)) << "listing must not load the library";
  std::vector<std::string> names;
  for (auto& [kind, name] : listed) names.push_back(std::string(kind_name(kind)) + ":" + name);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"controller:gain-controller", "controller:refusing-controller",
                                             "environment:throwing-task", "environment:walk",
                                             "value-function:mean-value"}));
}

TEST(PluginLibrary, MissingFileIsAClearError) {
  auto msg = error_of([] { PluginLibrary::load(dir / "pois-nothing.so"); });
  EXPECT_NE(msg.find("pois-nothing.so: does not exist"), std::string::npos) << msg;
}

TEST(PluginLibrary, LibraryWithoutTagIsRefusedBeforeLoading) {
  auto msg = error_of([] { PluginLibrary::load(dir / "pois-foreign.so"); });
  EXPECT_NE(msg.find("not a pois plugin"), std::string::npos) << msg;
  EXPECT_FALSE(is_loaded(dir / "pois-foreign.so"));
}

TEST(PluginLibrary, APluginOfThePreviousSdkIsRefused) {
  auto msg = error_of([] { PluginLibrary::load(dir / "pois-previousabi.so"); });
  EXPECT_NE(msg.find("ABI mismatch"), std::string::npos) << msg;
  const std::string only_sdk =
      "(sdk: plugin " + std::to_string(POIS_SDK_ABI - 1) + ", host " + std::to_string(POIS_SDK_ABI) + ")";
  EXPECT_NE(msg.find(only_sdk), std::string::npos) << msg;
}

TEST(PluginLibrary, AbiMismatchNamesTheDifferingFields) {
  auto msg = error_of([] { PluginLibrary::load(dir / "pois-otherabi.so"); });
  EXPECT_NE(msg.find("ABI mismatch"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sdk: plugin 999, host " POIS_STRINGIFY(POIS_SDK_ABI)), std::string::npos) << msg;
}

// The same testkit source built with Eigen's vectorisation off (another packet width and
// alignment, as a plugin built without the host's -march would have): refused by name.
TEST(PluginLibrary, PluginBuiltWithOtherCodegenFlagsIsRefused) {
  const std::string host = abi_tag();
  const auto simd = host.find(";eigen-simd=");
  ASSERT_NE(simd, std::string::npos) << host;
  auto msg = error_of([] { PluginLibrary::load(dir / "pois-otherflags.so"); });
  EXPECT_NE(msg.find("ABI mismatch"), std::string::npos) << msg;
  EXPECT_NE(msg.find("pois-otherflags.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("eigen-simd: plugin none, host " +
                     host.substr(simd + 12, host.find(';', simd + 1) - simd - 12)),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("eigen-align: plugin 0/0, host " + std::to_string(EIGEN_MAX_ALIGN_BYTES) + "/" +
                     std::to_string(EIGEN_MAX_STATIC_ALIGN_BYTES)),
            std::string::npos)
      << msg;
}

TEST(PluginLibrary, FactoryExceptionBecomesAComponentError) {
  auto lib = PluginLibrary::load(testkit);
  try {
    lib->create(*lib->find("refusing-controller"), Params::defaults(lib->find("refusing-controller")->schema),
                {});
    FAIL() << "expected an exception";
  } catch (const ComponentError& e) {
    EXPECT_EQ(e.origin(), "testkit/refusing-controller");
    EXPECT_NE(std::string(e.what()).find("refuses to be built"), std::string::npos);
  }
}

TEST(PluginLibrary, MethodExceptionBecomesAComponentError) {
  auto lib = PluginLibrary::load(testkit);
  const ComponentInfo& info = *lib->find("throwing-task");
  Context c;
  c.lanes = 2;
  auto env = std::static_pointer_cast<Environment>(guard_component(
      info.kind, lib->create(info, Params::defaults(info.schema), c), "testkit/throwing-task"));
  std::vector<double> obs(2), actions(2, 0.0), rewards(2);
  std::vector<std::uint8_t> active(2, 1), terminals(2);
  std::vector<Rng> rngs(2);
  env->reset(0, rngs[0], obs.data());
  try {
    env->step(actions.data(), active.data(), rngs.data(), obs.data(), rewards.data(), terminals.data());
    FAIL() << "expected an exception";
  } catch (const ComponentError& e) {
    EXPECT_EQ(e.origin(), "testkit/throwing-task");
    EXPECT_NE(std::string(e.what()).find("boom in step"), std::string::npos);
    // The method, and the lane whose task threw (TaskEnvironment's LaneError).
    EXPECT_EQ(e.method(), "step");
    EXPECT_EQ(e.lane(), std::optional<std::size_t>(0));
    EXPECT_EQ(std::string(e.what()), "component testkit/throwing-task, step(): boom in step");
  }
}

TEST(PluginLibrary, AValueFunctionWorksThroughItsGuard) {
  auto lib = PluginLibrary::load(testkit);
  const ComponentInfo& info = *lib->find("mean-value");
  Params p = Params::defaults(info.schema);
  p.set("offset", 0.5);
  auto v = std::static_pointer_cast<ValueFunction>(
      guard_component(info.kind, lib->create(info, p, {}), "testkit/mean-value"));
  Eigen::MatrixXd obs = Eigen::MatrixXd::Zero(1, 3);
  Eigen::VectorXd t = Eigen::VectorXd::Zero(3), y(3), values(3);
  y << 1, 2, 6;
  Rng rng(1);
  pois::fit_in_one_block(*v, obs, t, y, rng);
  v->predict(obs, t, values);
  EXPECT_EQ(values, Eigen::VectorXd::Constant(3, 3.5));
  EXPECT_EQ(v->state(), Eigen::VectorXd::Constant(1, 3.0));
  try {
    pois::fit_in_one_block(*v, Eigen::MatrixXd(1, 0), Eigen::VectorXd(), Eigen::VectorXd(), rng);
    FAIL() << "expected an exception";
  } catch (const ComponentError& e) {
    EXPECT_EQ(e.origin(), "testkit/mean-value");
    EXPECT_NE(std::string(e.what()).find("nothing to fit"), std::string::npos);
  }
}

TEST(PluginLibrary, ObjectsKeepTheirLibraryLoadedAndNoLonger) {
  std::shared_ptr<Component> object;
  {
    auto lib = PluginLibrary::load(testkit);
    const ComponentInfo& info = *lib->find("gain-controller");
    Context c;
    c.observation_space = Box::unbounded(1);
    object = lib->create(info, Params::defaults(info.schema), c);
  }
  // The library object is gone; the component still works, its code still mapped.
  ASSERT_TRUE(is_loaded(testkit));
  auto& controller = static_cast<Controller&>(*object);
  Eigen::MatrixXd params = Eigen::MatrixXd::Constant(1, 3, 2.0), obs(1, 3), actions(1, 3);
  obs << 1, 2, 3;
  controller.act(params, obs, actions);
  EXPECT_DOUBLE_EQ(actions(0, 2), -6.0);
  object.reset();
  EXPECT_FALSE(is_loaded(testkit)) << "the last object gone, the library must be unloaded";
}

TEST(Registry, SearchesNamedDirectoriesFirstAndExplainsMisses) {
  Registry registry({dir});
  EXPECT_EQ(registry.directories().front(), fs::weakly_canonical(dir));
  EXPECT_EQ(registry.locate("testkit"), fs::weakly_canonical(dir) / "pois-testkit.so");
  auto msg = error_of([&] { registry.locate("absent"); });
  EXPECT_NE(msg.find("no plugin library \"absent\" (pois-absent.so)"), std::string::npos) << msg;
  EXPECT_NE(msg.find(fs::weakly_canonical(dir).string()), std::string::npos) << msg;
  // The same library is loaded once.
  EXPECT_EQ(registry.load("testkit").get(), registry.load("testkit").get());
  // Paths are taken as paths.
  EXPECT_EQ(registry.locate("pois-testkit.so", dir), dir / "pois-testkit.so");
}

// Issue 27, item 5: a misspelt name gets the nearest names of the search directories.
TEST(Registry, AMisspeltPluginNameGetsTheNearestNames) {
  Registry registry({dir});
  for (const char* slip : {"testkt", "tsetkit", "testkits", "Testkit"}) {
    const auto msg = error_of([&] { registry.locate(slip); });
    EXPECT_NE(msg.find("no plugin library \"" + std::string(slip) + "\""), std::string::npos) << msg;
    EXPECT_NE(msg.find("; did you mean \"testkit\"? Otherwise set [plugins] paths"), std::string::npos)
        << msg;
  }
  // A name far from every library's gets no guess.
  const auto far = error_of([&] { registry.locate("absent"); });
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << far;
  EXPECT_NE(far.find("; set [plugins] paths"), std::string::npos) << far;
}

TEST(Registry, ReadsPoisPluginPath) {
  ::setenv("POIS_PLUGIN_PATH", ("/nonexistent:" + dir.string()).c_str(), 1);
  auto dirs = Registry::standard_directories();
  ::unsetenv("POIS_PLUGIN_PATH");
  ASSERT_FALSE(dirs.empty());
  EXPECT_EQ(dirs.front(), fs::weakly_canonical(dir));
}

TEST(Registry, DiscoversPluginFilesByName) {
  Registry registry({dir});
  std::vector<std::string> names;
  for (const auto& p : registry.discover()) names.push_back(plugin_name_from_path(p));
  EXPECT_NE(std::find(names.begin(), names.end(), "testkit"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "foreign"), names.end());
}

namespace {

const fs::path algokit_dir = POIS_TEST_ALGORITHM_DIR;

// A manifest of the lqg with a linear controller and algorithm `name` (and `plugin`).
std::string algokit_manifest(const std::string& name, const std::string& plugin = "") {
  std::string m = "[plugins]\npaths = [\"" + algokit_dir.string() +
                  "\"]\n\n[run]\niterations = 2\nepisodes = 5\n"
                  "horizon = 10\nthreads = 1\n\n[algorithm]\nname = \"" +
                  name + "\"\n";
  if (!plugin.empty()) m += "plugin = \"" + plugin + "\"\n";
  return m +
         "\n[environment]\nplugin = \"analytic\"\ncomponent = \"lqg\"\n\n[policy]\nplugin = \"gaussian\"\n"
         "component = \"linear-controller\"\n";
}

ResolvedManifest resolve_text(const std::string& text) {
  const ManifestDocument doc = ManifestDocument::parse_string(text, "m.toml", {});
  Registry registry(plugin_directories(doc));
  return resolve_manifest(doc, registry);
}

}  // namespace

TEST(AlgorithmRegistry, ANameServesFromTheFirstLibraryAndTheOthersAreShadowed) {
  Registry registry({algokit_dir});
  const auto libraries = registry.algorithm_libraries("p-pois");
  ASSERT_EQ(libraries.size(), 2u);
  EXPECT_EQ(libraries[0].filename(), "pois-algokit.so");
  EXPECT_EQ(libraries[1].filename(), "pois-pois.so");
  const auto shadowed = registry.shadowed_algorithms();
  ASSERT_EQ(shadowed.size(), 1u);
  EXPECT_EQ(shadowed[0].name, "p-pois");
  EXPECT_EQ(shadowed[0].library.filename(), "pois-pois.so");

  EXPECT_EQ(resolve_text(algokit_manifest("p-pois")).algorithm_plugin, "algokit");
  const ResolvedManifest picked = resolve_text(algokit_manifest("p-pois", "pois"));
  EXPECT_EQ(picked.algorithm_plugin, "pois");
  EXPECT_EQ(picked.algorithm_library->name(), "pois");
  // The manifest copy names the library; the fingerprint does not.
  EXPECT_NE(to_toml(picked).find("[algorithm]\nname = \"p-pois\"\nplugin = \"pois\"\n"), std::string::npos);
  EXPECT_EQ(results_toml(picked).find("plugin = \"pois\""), std::string::npos) << results_toml(picked);
}

TEST(AlgorithmRegistry, AConstructorThatThrowsIsRefusedAtTheAlgorithmTable) {
  const std::string text = algokit_manifest("throwing-start");
  const std::string what = error_of([&] { Experiment e(resolve_text(text)); });
  EXPECT_NE(what.find("m.toml:10:1: throwing-start: refuses to start"), std::string::npos) << what;
  const std::string column =
      error_of([&] { Experiment e(resolve_text(algokit_manifest("repeated-column"))); });
  EXPECT_NE(column.find("algokit/repeated-column"), std::string::npos) << column;
  EXPECT_NE(column.find("column \"bound\" repeats a progress.csv column"), std::string::npos) << column;
}

TEST(AlgorithmRegistry, AThrowingUpdateNamesTheMethodTheIterationAndTheEpisode) {
  Experiment experiment(resolve_text(algokit_manifest("throwing-update")));
  const fs::path out = fs::temp_directory_path() / ("pois-throwing-update-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string what = error_of([&] { run_experiment(experiment, out, nullptr); });
  fs::remove_all(out);
  EXPECT_NE(what.find("component algokit/throwing-update, update() in iteration 1 (update), episode 3: its "
                      "return is not usable"),
            std::string::npos)
      << what;
}
