// The critics' cost on one batch of N = 100 episodes of H = 500 steps (T = 50000 states),
// with their declared defaults: what a baseline pays per iteration to predict and fit its
// value function. Cart-pole's 4 observation dimensions, and a PPO-sized fit (Hopper's 11)
// through the host's driver (algorithms/shared/value_fit: the batch's 64 blocks, each
// minibatch's members summed block by block) against the same rounds over one block.
//   build/tests/benchmarks/critics_benchmark --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <pois/rng.hpp>
#include <pois/value_function_fit.hpp>

#include "linear_feature_baseline.hpp"
#include "mlp_value_function.hpp"
#include "pois/algorithms/value_fit.hpp"

namespace {

constexpr Eigen::Index episodes = 100, horizon = 500;

struct Batch {
  Eigen::MatrixXd observations;
  Eigen::VectorXd time_steps, targets;
  pois::Batch host;  // the same states as the host's batch: offsets and observations
  explicit Batch(Eigen::Index obs_dim)
      : observations(obs_dim, episodes * horizon),
        time_steps(episodes * horizon),
        targets(episodes * horizon) {
    pois::Rng rng(1);
    for (Eigen::Index k = 0; k < time_steps.size(); ++k) {
      for (Eigen::Index i = 0; i < obs_dim; ++i) observations(i, k) = rng.normal();
      time_steps(k) = static_cast<double>(k % horizon);
      targets(k) = (1.0 - std::pow(0.99, static_cast<double>(horizon) - time_steps(k))) / 0.01 +
                   observations.col(k).squaredNorm();
    }
    host.observations = observations;
    for (Eigen::Index i = 0; i <= episodes; ++i)
      host.offsets.push_back(static_cast<std::size_t>(i * horizon));
  }
};

template <class V>
V make(Eigen::Index obs_dim) {
  pois::Context c;
  c.observation_space = pois::Box::unbounded(static_cast<std::size_t>(obs_dim));
  return V(pois::Params::defaults(V::schema()), c);
}

// The host's fit: rounds summed over the batch's blocks.
template <class V, Eigen::Index obs_dim>
void BM_Fit(benchmark::State& state) {
  const Batch b(obs_dim);
  V v = make<V>(obs_dim);
  pois::BlockSums sums;
  sums.set_layout(b.host, nullptr);
  pois::Rng rng(2);
  for (auto _ : state) pois::fit_value_function(v, sums, b.host, b.time_steps, b.targets, rng);
  state.counters["states"] = static_cast<double>(b.targets.size());
}

// The same rounds with the whole batch as one block (each minibatch in one add_partial).
template <class V, Eigen::Index obs_dim>
void BM_FitOneBlock(benchmark::State& state) {
  const Batch b(obs_dim);
  V v = make<V>(obs_dim);
  pois::Rng rng(2);
  for (auto _ : state) pois::fit_in_one_block(v, b.observations, b.time_steps, b.targets, rng);
}

template <class V>
void BM_Predict(benchmark::State& state) {
  const Batch b(4);
  V v = make<V>(4);
  pois::Rng rng(2);
  pois::fit_in_one_block(v, b.observations, b.time_steps, b.targets, rng);
  Eigen::VectorXd values(b.targets.size());
  for (auto _ : state) {
    v.predict(b.observations, b.time_steps, values);
    benchmark::DoNotOptimize(values.data());
  }
}

using pois::critics_plugin::LinearFeatureBaseline;
using pois::critics_plugin::MlpValueFunction;
BENCHMARK(BM_Fit<LinearFeatureBaseline, 4>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Predict<LinearFeatureBaseline>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fit<MlpValueFunction, 4>)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Predict<MlpValueFunction>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fit<MlpValueFunction, 11>)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_FitOneBlock<MlpValueFunction, 11>)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
