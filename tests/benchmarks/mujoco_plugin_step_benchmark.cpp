// (a) Cost of a Swimmer environment step through the mujoco plugin as the run loop calls it
// (the library loaded at run time by pois::Registry, the component created by
// pois::PluginLibrary, wrapped by guard_component, called through pois::Environment)
// against a raw MuJoCo loop on the same model file and actions: ctrl, 50 mj_step, mj_forward,
// mj_subtreeVel, observation, reward, written here by hand. Target: plugin / raw <= 1.05.
// (b) ns per environment step of every task through the plugin (swinging actions,
// resetting after terminal steps, untimed).
//
//   build/tests/benchmarks/mujoco_plugin_step_benchmark --benchmark_repetitions=5
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pois/environment.hpp"
#include "pois/rng.hpp"
#include "registry/guarded.hpp"
#include "registry/plugin_library.hpp"
#include "registry/registry.hpp"

namespace {

// Keeps the registry (and so the library) alive as long as the environment.
struct PluginEnvironment {
  std::unique_ptr<pois::Registry> registry;
  std::shared_ptr<pois::PluginLibrary> library;
  std::shared_ptr<pois::Environment> environment;
};

PluginEnvironment load(const std::string& task, std::size_t lanes) {
  PluginEnvironment p;
  p.registry = std::make_unique<pois::Registry>();
  p.library = p.registry->load("mujoco");
  const pois::ComponentInfo* info = p.library->find(task);
  if (!info) throw std::runtime_error("the mujoco plugin has no " + task);
  pois::Context context;
  context.lanes = lanes;
  auto inner = p.library->create(*info, pois::Params::defaults(info->schema), context);
  p.environment = std::static_pointer_cast<pois::Environment>(
      pois::guard_component(pois::Kind::environment, std::move(inner), "mujoco/" + task));
  return p;
}

// The swimmer's action at step t, the same for both loops.
void swim_action(std::uint64_t t, double* a) {
  a[0] = 0.8 * std::sin(0.3 * static_cast<double>(t));
  a[1] = 0.8 * std::cos(0.3 * static_cast<double>(t));
}

// rllab's swimmer step written against MuJoCo directly, on the plugin's shipped model file.
struct RawSwimmer {
  RawSwimmer(const std::filesystem::path& file, const double* start_obs) {
    char error[1000] = "";
    m = mj_loadXML(file.c_str(), nullptr, error, sizeof error);
    if (!m) throw std::runtime_error(error);
    d = mj_makeData(m);
    torso = mj_name2id(m, mjOBJ_BODY, "torso");
    for (int i = 0; i < 5; ++i) d->qpos[i] = start_obs[i];
    for (int i = 0; i < 5; ++i) d->qvel[i] = start_obs[5 + i];
    mj_forward(m, d);
  }
  ~RawSwimmer() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  double step(const double* a, double* obs) {
    for (int i = 0; i < 2; ++i) d->ctrl[i] = 50.0 * std::clamp(a[i], -1.0, 1.0);
    for (int s = 0; s < 50; ++s) mj_step(m, d);
    mj_forward(m, d);
    mj_subtreeVel(m, d);
    for (int i = 0; i < 5; ++i) obs[i] = d->qpos[i];
    for (int i = 0; i < 5; ++i) obs[5 + i] = d->qvel[i];
    for (int i = 0; i < 3; ++i) obs[10 + i] = d->subtree_com[3 * torso + i];
    const double u0 = d->ctrl[0] / 50.0, u1 = d->ctrl[1] / 50.0;
    return d->subtree_linvel[3 * torso] - 0.005 * (u0 * u0 + u1 * u1);
  }
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int torso = 0;
};

std::filesystem::path swimmer_file(const PluginEnvironment& p) {
  return p.library->path().parent_path() / "mujoco/swimmer.xml";
}

// The raw loop is the plugin's: 300 steps from the same reset give the same observations
// and rewards, bit for bit.
bool same_as_plugin() {
  PluginEnvironment p = load("swimmer", 1);
  std::vector<double> obs(13), raw_obs(13);
  pois::Rng rng(1);
  p.environment->reset(0, rng, obs.data());
  RawSwimmer raw(swimmer_file(p), obs.data());
  const std::uint8_t active = 1;
  std::uint8_t terminal = 0;
  double reward = 0.0, a[2];
  for (std::uint64_t t = 0; t < 300; ++t) {
    swim_action(t, a);
    p.environment->step(a, &active, &rng, obs.data(), &reward, &terminal);
    const double raw_reward = raw.step(a, raw_obs.data());
    if (obs != raw_obs || reward != raw_reward) return false;
  }
  return true;
}

void BM_SwimmerPluginStep(benchmark::State& state) {
  const std::size_t lanes = static_cast<std::size_t>(state.range(0));
  PluginEnvironment p = load("swimmer", lanes);
  pois::Environment& env = *p.environment;
  std::vector<double> obs(13 * lanes), rewards(lanes), actions(2 * lanes);
  std::vector<std::uint8_t> active(lanes, 1), terminals(lanes, 0);
  std::vector<pois::Rng> rngs(lanes, pois::Rng(1));
  for (std::size_t k = 0; k < lanes; ++k) env.reset(k, rngs[k], obs.data() + 13 * k);
  std::uint64_t t = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < lanes; ++k) swim_action(t, actions.data() + 2 * k);
    env.step(actions.data(), active.data(), rngs.data(), obs.data(), rewards.data(), terminals.data());
    ++t;
    benchmark::DoNotOptimize(obs.data());
    benchmark::DoNotOptimize(rewards.data());
  }
  state.counters["ns_per_lane_step"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(lanes),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SwimmerPluginStep)->Arg(1)->Arg(16);

void BM_SwimmerRawMujocoStep(benchmark::State& state) {
  if (!same_as_plugin()) {
    state.SkipWithError("the raw loop does not reproduce the plugin's observations");
    return;
  }
  std::vector<double> obs(13);
  std::filesystem::path file;
  {
    PluginEnvironment p = load("swimmer", 1);
    pois::Rng rng(1);
    p.environment->reset(0, rng, obs.data());
    file = swimmer_file(p);
  }
  RawSwimmer raw(file, obs.data());
  std::uint64_t t = 0;
  double a[2], reward = 0.0;
  for (auto _ : state) {
    swim_action(t++, a);
    reward = raw.step(a, obs.data());
    benchmark::DoNotOptimize(obs.data());
    benchmark::DoNotOptimize(reward);
  }
}
BENCHMARK(BM_SwimmerRawMujocoStep);

// Every task through the plugin, one lane: swinging actions, an untimed reset after a
// terminal step.
void task_step(benchmark::State& state, const std::string& task) {
  PluginEnvironment p = load(task, 1);
  pois::Environment& env = *p.environment;
  const std::size_t na = env.action_space().dim();
  std::vector<double> obs(env.observation_space().dim()), a(na);
  pois::Rng rng(1);
  env.reset(0, rng, obs.data());
  const std::uint8_t active = 1;
  std::uint8_t terminal = 0;
  double reward = 0.0;
  std::uint64_t t = 0, episodes = 1;
  for (auto _ : state) {
    for (std::size_t i = 0; i < na; ++i)
      a[i] = 0.7 * std::sin(0.3 * static_cast<double>(t) + static_cast<double>(i));
    env.step(a.data(), &active, &rng, obs.data(), &reward, &terminal);
    ++t;
    if (terminal) {
      state.PauseTiming();
      env.reset(0, rng, obs.data());
      ++episodes;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(obs.data());
  }
  state.counters["steps_per_episode"] = static_cast<double>(t) / static_cast<double>(episodes);
}
BENCHMARK_CAPTURE(task_step, swimmer, std::string("swimmer"));
BENCHMARK_CAPTURE(task_step, inverted_double_pendulum, std::string("inverted-double-pendulum"));
BENCHMARK_CAPTURE(task_step, hopper, std::string("hopper"));
BENCHMARK_CAPTURE(task_step, walker2d, std::string("walker2d"));
BENCHMARK_CAPTURE(task_step, half_cheetah, std::string("half-cheetah"));
BENCHMARK_CAPTURE(task_step, ant, std::string("ant"));

}  // namespace
