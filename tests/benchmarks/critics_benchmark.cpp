// The critics' cost on one batch of N = 100 episodes of H = 500 steps (T = 50000 states of
// the classic cart-pole's 4 dimensions), with their declared defaults: what a baseline
// pays per iteration to predict and fit its value function.
//   build/tests/benchmarks/critics_benchmark --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <pois/rng.hpp>

#include "linear_feature_baseline.hpp"
#include "mlp_value_function.hpp"

namespace {

constexpr Eigen::Index obs_dim = 4, episodes = 100, horizon = 500;

struct Batch {
  Eigen::MatrixXd observations{obs_dim, episodes* horizon};
  Eigen::VectorXd time_steps{episodes * horizon}, targets{episodes * horizon};
  Batch() {
    pois::Rng rng(1);
    for (Eigen::Index k = 0; k < time_steps.size(); ++k) {
      for (Eigen::Index i = 0; i < obs_dim; ++i) observations(i, k) = rng.normal();
      time_steps(k) = static_cast<double>(k % horizon);
      targets(k) = (1.0 - std::pow(0.99, static_cast<double>(horizon) - time_steps(k))) / 0.01 +
                   observations.col(k).squaredNorm();
    }
  }
};

template <class V>
V make() {
  pois::Context c;
  c.observation_space = pois::Box::unbounded(obs_dim);
  return V(pois::Params::defaults(V::schema()), c);
}

template <class V>
void BM_Fit(benchmark::State& state) {
  const Batch b;
  V v = make<V>();
  pois::Rng rng(2);
  for (auto _ : state) v.fit(b.observations, b.time_steps, b.targets, rng);
  state.counters["states"] = static_cast<double>(b.targets.size());
}

template <class V>
void BM_Predict(benchmark::State& state) {
  const Batch b;
  V v = make<V>();
  pois::Rng rng(2);
  v.fit(b.observations, b.time_steps, b.targets, rng);
  Eigen::VectorXd values(b.targets.size());
  for (auto _ : state) {
    v.predict(b.observations, b.time_steps, values);
    benchmark::DoNotOptimize(values.data());
  }
}

using pois::critics_plugin::LinearFeatureBaseline;
using pois::critics_plugin::MlpValueFunction;
BENCHMARK(BM_Fit<LinearFeatureBaseline>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Predict<LinearFeatureBaseline>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fit<MlpValueFunction>)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Predict<MlpValueFunction>)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
