// Cost per step of every Box2D task through pois::TaskEnvironment, resets included, and of
// a reset. The comparison with a raw Box2D loop is tests/benchmarks/box2d_plugin_step_benchmark,
// which steps the loaded plugin as the run loop does.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "acrobot.hpp"
#include "cartpole.hpp"
#include "double_inverted_pendulum.hpp"
#include "inverted_pendulum.hpp"
#include "mountain_car.hpp"
#include "pois/environment.hpp"

using namespace pois::box2d_plugin;

namespace {

// Every task with a swinging action, resets included (fresh world per episode).
template <class T>
void BM_TaskEpisodeStep(benchmark::State& state) {
  pois::TaskEnvironment<T> env(pois::Params::defaults(T::schema()), pois::Context{});
  std::vector<double> obs(env.observation_space().dim());
  pois::Rng rng(1);
  env.reset(0, rng, obs.data());
  const std::uint8_t active = 1;
  double reward = 0.0;
  std::uint8_t terminal = 0;
  std::int64_t t = 0, resets = 0;
  for (auto _ : state) {
    const double action = std::sin(0.05 * static_cast<double>(t++));
    env.step(&action, &active, &rng, obs.data(), &reward, &terminal);
    if (terminal || t % 500 == 0) {
      env.reset(0, rng, obs.data());
      ++resets;
    }
    benchmark::DoNotOptimize(obs.data());
  }
  state.counters["resets_per_step"] = static_cast<double>(resets) / static_cast<double>(t);
}
BENCHMARK(BM_TaskEpisodeStep<CartPole>);
BENCHMARK(BM_TaskEpisodeStep<InvertedPendulum>);
BENCHMARK(BM_TaskEpisodeStep<MountainCar>);
BENCHMARK(BM_TaskEpisodeStep<Acrobot>);
BENCHMARK(BM_TaskEpisodeStep<DoubleInvertedPendulum>);

// Mountain Car without time-of-impact sub-stepping (continuous_physics = false).
void BM_MountainCarDiscreteStep(benchmark::State& state) {
  pois::Params p = pois::Params::defaults(MountainCar::schema());
  p.set("continuous_physics", false);
  MountainCar task(p);
  pois::Rng rng(1);
  double obs[2];
  task.reset(rng, obs);
  std::int64_t t = 0;
  for (auto _ : state) {
    const double action = std::sin(0.05 * static_cast<double>(t++));
    if (task.step(&action, rng, obs).terminal || t % 500 == 0) task.reset(rng, obs);
    benchmark::DoNotOptimize(obs);
  }
}
BENCHMARK(BM_MountainCarDiscreteStep);

void BM_CartPoleReset(benchmark::State& state) {
  CartPole task(pois::Params::defaults(CartPole::schema()));
  pois::Rng rng(1);
  double obs[4];
  for (auto _ : state) {
    task.reset(rng, obs);
    benchmark::DoNotOptimize(obs);
  }
}
BENCHMARK(BM_CartPoleReset);

}  // namespace

BENCHMARK_MAIN();
