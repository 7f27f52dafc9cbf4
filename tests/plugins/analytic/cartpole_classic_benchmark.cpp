// ns per classic cart-pole step with a 4-weight linear controller, the framework's
// performance reference (target about 25 ns on our 2-core machines), directly and
// through the lane adapter's virtual interface.
#include <benchmark/benchmark.h>

#include "cartpole_classic.hpp"

namespace {

using pois::analytic_plugin::CartPoleClassic;

// Weights that balance the pole (episodes run to the horizon, then restart).
constexpr double weights[4] = {0.1, 0.3, 3.0, 0.5};
constexpr int horizon = 500;

void BM_CartPoleClassicStep(benchmark::State& state) {
  CartPoleClassic task(pois::Params::defaults(CartPoleClassic::schema()));
  pois::Rng rng(1);
  double obs[4];
  task.reset(rng, obs);
  int t = 0;
  for (auto _ : state) {
    const double a = weights[0] * obs[0] + weights[1] * obs[1] + weights[2] * obs[2] + weights[3] * obs[3];
    const pois::Transition tr = task.step(&a, rng, obs);
    benchmark::DoNotOptimize(tr);
    if (tr.terminal || ++t == horizon) {
      task.reset(rng, obs);
      t = 0;
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CartPoleClassicStep);

// One lane through pois::Environment::step (one virtual call per step).
void BM_CartPoleClassicLaneStep(benchmark::State& state) {
  pois::TaskEnvironment<CartPoleClassic> concrete(pois::Params::defaults(CartPoleClassic::schema()),
                                                  pois::Context{});
  pois::Environment& env = concrete;
  pois::Rng rng(1);
  double obs[4], reward;
  std::uint8_t terminal = 0;
  const std::uint8_t active = 1;
  env.reset(0, rng, obs);
  int t = 0;
  for (auto _ : state) {
    const double a = weights[0] * obs[0] + weights[1] * obs[1] + weights[2] * obs[2] + weights[3] * obs[3];
    env.step(&a, &active, &rng, obs, &reward, &terminal);
    benchmark::DoNotOptimize(reward);
    if (terminal || ++t == horizon) {
      env.reset(0, rng, obs);
      t = 0;
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CartPoleClassicLaneStep);

}  // namespace

BENCHMARK_MAIN();
