// The framework's P-POIS against the hand-written, single-file one on the classic
// cart-pole (N = 100, H = 500, one thread), in the same process and run, interleaved so
// both see the same machine. Reports CPU nanoseconds per environment step of each (the
// sampler runs on the calling thread when run.threads = 1, so the thread's CPU clock
// measures the whole iteration: rollouts and offline phase) and their ratio.
#include <benchmark/benchmark.h>
#include <time.h>

#include <filesystem>
#include <memory>

#include "handwritten_ppois.hpp"
#include "manifest/document.hpp"
#include "manifest/resolve.hpp"
#include "run/experiment.hpp"
#include "run/run_loop.hpp"

namespace {

namespace fs = std::filesystem;

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Measured {
  double cpu_seconds = 0;
  double steps = 0;
  double last_return = 0;
};

Measured handwritten(std::uint64_t seed, int iterations) {
  const double t0 = thread_cpu_seconds();
  const auto r = pois::handwritten::run_handwritten_ppois(seed, iterations, 100, 500);
  Measured m;
  m.cpu_seconds = thread_cpu_seconds() - t0;
  m.steps = static_cast<double>(r.timesteps);
  m.last_return = r.mean_returns.back();
  return m;
}

Measured framework(std::uint64_t seed, int iterations, int lanes) {
  auto doc = pois::ManifestDocument::parse_file(fs::path(POIS_MANIFEST_DIR) / "cartpole-classic-ppois.toml");
  doc.apply_override("run.threads=1");
  doc.apply_override("run.seed=" + std::to_string(seed));
  doc.apply_override("run.iterations=" + std::to_string(iterations));
  doc.apply_override("run.lanes=" + std::to_string(lanes));
  pois::Registry registry(pois::plugin_directories(doc));
  auto resolved = pois::resolve_manifest(doc, registry);
  pois::Experiment experiment(resolved);
  const fs::path dir = fs::temp_directory_path() / ("pois-overhead-bench-" + std::to_string(::getpid()));
  const double t0 = thread_cpu_seconds();
  const auto outcome = pois::run_experiment(experiment, dir, nullptr);
  Measured m;
  m.cpu_seconds = thread_cpu_seconds() - t0;
  m.steps = static_cast<double>(outcome.timesteps);
  m.last_return = outcome.last_return_mean;
  fs::remove_all(dir);
  return m;
}

// Both implementations per benchmark iteration, same seed, alternating which goes first.
void BM_PpoisCartPoleOverhead(benchmark::State& state) {
  const int iterations = static_cast<int>(state.range(0));
  const int lanes = static_cast<int>(state.range(1));
  Measured h_total, f_total;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    Measured h, f;
    if (seed % 2) {
      h = handwritten(seed, iterations);
      f = framework(seed, iterations, lanes);
    } else {
      f = framework(seed, iterations, lanes);
      h = handwritten(seed, iterations);
    }
    ++seed;
    h_total.cpu_seconds += h.cpu_seconds;
    h_total.steps += h.steps;
    f_total.cpu_seconds += f.cpu_seconds;
    f_total.steps += f.steps;
    f_total.last_return = f.last_return;
    h_total.last_return = h.last_return;
  }
  const double h_ns = 1e9 * h_total.cpu_seconds / h_total.steps;
  const double f_ns = 1e9 * f_total.cpu_seconds / f_total.steps;
  state.counters["handwritten_ns_per_step"] = h_ns;
  state.counters["framework_ns_per_step"] = f_ns;
  state.counters["ratio"] = f_ns / h_ns;
  state.counters["framework_last_return"] = f_total.last_return;
  state.counters["handwritten_last_return"] = h_total.last_return;
}

// Arguments: iterations per run, run.lanes.
BENCHMARK(BM_PpoisCartPoleOverhead)
    ->ArgNames({"iterations", "lanes"})
    ->Args({20, 4})
    ->Args({20, 8})
    ->Args({20, 16})
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond);

}  // namespace
