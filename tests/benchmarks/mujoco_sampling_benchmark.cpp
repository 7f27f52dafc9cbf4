// Thread scaling of P-POIS sampling on the MuJoCo Swimmer: pois::Sampler::collect of one
// batch (N = 100, H = 500) of apps/manifests/paper/swimmer-ppois.toml with run.threads 1
// and 2; environment steps per second is the `steps_per_s` counter. Target on a quiet
// machine: 2 threads >= 1.8x one thread. Swimmer episodes never end early, so every batch
// is 50 000 steps whatever the hyperpolicy; the initial one is used.
//
//   build/tests/benchmarks/mujoco_sampling_benchmark --benchmark_repetitions=3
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
  auto doc = pois::ManifestDocument::parse_file(std::string(POIS_PAPER_MANIFEST_DIR) + "/swimmer-ppois.toml");
  doc.apply_override("run.threads=" + std::to_string(threads));
  r->registry = std::make_unique<pois::Registry>(pois::plugin_directories(doc));
  r->manifest = pois::resolve_manifest(doc, *r->registry);
  r->experiment = std::make_unique<pois::Experiment>(r->manifest);
  return r;
}

void BM_PPoisSwimmerSample(benchmark::State& state) {
  auto r = build(state.range(0));
  pois::Experiment& e = *r->experiment;
  const Eigen::VectorXd x = e.algorithm().parameters();
  std::uint64_t iteration = 1, steps = 0;
  const double cpu_start = process_cpu_seconds();
  for (auto _ : state) {
    e.sampler().collect(iteration++, x, e.batch());
    steps += e.batch().timesteps();
  }
  state.counters["process_cpu_ns_per_step"] =
      1e9 * (process_cpu_seconds() - cpu_start) / static_cast<double>(steps);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
// Real (wall-clock) time: CPU time of the calling thread would not count the pool's work.
BENCHMARK(BM_PPoisSwimmerSample)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
