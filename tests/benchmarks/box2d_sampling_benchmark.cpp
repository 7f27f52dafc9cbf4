// (b) Thread scaling of P-POIS sampling on the Box2D cart-pole: pois::Sampler::collect of
// one batch (N = 100, H = 500) of apps/manifests/paper/cartpole-ppois.toml with run.threads
// 1 and 2; environment steps per second is the `steps_per_s` counter. Target: 2 threads
// >= 1.7x one thread. Two behavioural points: the initial hyperpolicy (iteration 1: short
// episodes, the pole falls within a few dozen steps) and the hyperpolicy after 15 P-POIS
// iterations of seed 1 (long episodes, as in most of a run).
//
//   build/tests/benchmarks/box2d_sampling_benchmark --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <cstdint>
#include <ctime>
#include <memory>
#include <string>

#include "manifest/document.hpp"
#include "manifest/resolve.hpp"
#include "run/experiment.hpp"

namespace {

// CPU time of the whole process (every thread), in seconds.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Run {
  std::unique_ptr<pois::Registry> registry;  // outlives everything made from its libraries
  pois::ResolvedManifest manifest;
  std::unique_ptr<pois::Experiment> experiment;
};

std::unique_ptr<Run> build(std::int64_t threads) {
  auto r = std::make_unique<Run>();
  auto doc =
      pois::ManifestDocument::parse_file(std::string(POIS_PAPER_MANIFEST_DIR) + "/cartpole-ppois.toml");
  doc.apply_override("run.threads=" + std::to_string(threads));
  r->registry = std::make_unique<pois::Registry>(pois::plugin_directories(doc));
  r->manifest = pois::resolve_manifest(doc, *r->registry);
  r->experiment = std::make_unique<pois::Experiment>(r->manifest);
  return r;
}

// The behavioural point after `iterations` updates (one thread: the batch, and so the
// point, is the same for any thread count).
Eigen::VectorXd trained_point(int iterations) {
  static Eigen::VectorXd cached;
  if (cached.size() == 0) {
    auto r = build(1);
    pois::Experiment& e = *r->experiment;
    for (int i = 1; i <= iterations; ++i) {
      e.sampler().collect(static_cast<std::uint64_t>(i), e.algorithm().parameters(), e.batch());
      e.algorithm().update(e.batch());
    }
    cached = e.algorithm().parameters();
  }
  return cached;
}

void collect(benchmark::State& state, bool trained) {
  auto r = build(state.range(0));
  pois::Experiment& e = *r->experiment;
  const Eigen::VectorXd x = trained ? trained_point(15) : e.algorithm().parameters();
  std::uint64_t iteration = 1, steps = 0;
  const double cpu_start = process_cpu_seconds();
  for (auto _ : state) {
    e.sampler().collect(trained ? 16 : iteration, x, e.batch());
    steps += e.batch().timesteps();
    ++iteration;
  }
  // Process CPU per step: on a loaded machine the wall-clock rate cannot show scaling, but
  // equal CPU per step with 1 and 2 threads means the second thread adds no work.
  state.counters["process_cpu_ns_per_step"] =
      1e9 * (process_cpu_seconds() - cpu_start) / static_cast<double>(steps);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["steps_per_batch"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
}

void BM_PPoisCartPoleSampleInitial(benchmark::State& state) {
  collect(state, false);
}
void BM_PPoisCartPoleSampleTrained(benchmark::State& state) {
  collect(state, true);
}
// Real (wall-clock) time: CPU time of the calling thread would not count the pool's work.
BENCHMARK(BM_PPoisCartPoleSampleInitial)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PPoisCartPoleSampleTrained)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
