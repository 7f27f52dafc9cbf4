// The hand-written P-POIS baseline: nanoseconds per environment step (N = 100, H = 500),
// whole algorithm (ns_per_step wall clock, cpu_ns_per_step CPU time) and rollouts only
// (sampling_ns_per_step, wall clock).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "handwritten_ppois.hpp"

namespace {

void BM_HandwrittenPpoisCartPole(benchmark::State& state) {
  const int iterations = static_cast<int>(state.range(0));
  double total = 0.0, sampling = 0.0, steps = 0.0, last_return = 0.0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    const auto r = pois::handwritten::run_handwritten_ppois(seed++, iterations, 100, 500);
    benchmark::DoNotOptimize(r.final_rho.data());
    total += r.total_seconds;
    sampling += r.sampling_seconds;
    steps += static_cast<double>(r.timesteps);
    last_return = r.mean_returns.back();
  }
  // Wall clock inside the run (steady_clock), and the benchmark's CPU time per step, which
  // is the fairer number on a loaded machine.
  state.counters["ns_per_step"] = benchmark::Counter(1e9 * total / steps);
  state.counters["cpu_ns_per_step"] =
      benchmark::Counter(1e-9 * steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["sampling_ns_per_step"] = benchmark::Counter(1e9 * sampling / steps);
  state.counters["steps_per_run"] = benchmark::Counter(steps / static_cast<double>(state.iterations()));
  state.counters["final_mean_return"] = benchmark::Counter(last_return);
}

BENCHMARK(BM_HandwrittenPpoisCartPole)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
