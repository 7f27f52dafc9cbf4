// The sampling hot path allocates nothing per step, in the host and in the plugins: a
// whole batch of tens of thousands of steps may allocate only a handful of per-iteration
// buffers (the batch's step matrices when the number of steps changes).
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>

#include "manifest/document.hpp"
#include "manifest/resolve.hpp"
#include "run/experiment.hpp"

namespace {
std::atomic<long> allocations{0};
std::atomic<bool> counting{false};
using malloc_fn = void* (*)(std::size_t);
}  // namespace

// Every malloc of the process, the plugins' included (the executable exports it).
extern "C" void* malloc(std::size_t size) {
  static malloc_fn real = reinterpret_cast<malloc_fn>(dlsym(RTLD_NEXT, "malloc"));
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  return real(size);
}

namespace {

std::string manifest(const std::string& algorithm, const std::string& policy) {
  return "[run]\nseed = 4\nepisodes = 60\nhorizon = 400\nthreads = 1\nlanes = 8\n\n"
         "[algorithm]\nname = \"" + algorithm + "\"\n\n"
         "[environment]\nplugin = \"analytic\"\ncomponent = \"cartpole-classic\"\n\n"
         "[policy]\nplugin = \"gaussian\"\ncomponent = \"" + policy + "\"\n";
}

// Allocations during the third batch of a run at fixed parameters.
long allocations_per_batch(const std::string& text, std::size_t& steps) {
  auto doc = pois::ManifestDocument::parse_string(text, "hot-path.toml", ".");
  std::unique_ptr<pois::Registry> registry;
  auto resolved = pois::resolve_manifest(doc, registry);
  pois::Experiment experiment(resolved);
  const Eigen::VectorXd x = experiment.algorithm().parameters();
  experiment.sampler().collect(0, x, experiment.batch());
  experiment.sampler().collect(1, x, experiment.batch());
  allocations = 0;
  counting = true;
  experiment.sampler().collect(2, x, experiment.batch());
  counting = false;
  steps = experiment.batch().timesteps();
  return allocations.load();
}

}  // namespace

TEST(HotPath, ParameterBasedSamplingAllocatesNothingPerStep) {
  std::size_t steps = 0;
  const long n = allocations_per_batch(manifest("p-pois", "linear-controller"), steps);
  EXPECT_GT(steps, 600u);
  EXPECT_LE(n, 4) << n << " allocations for " << steps << " steps";
}

TEST(HotPath, ActionBasedSamplingAllocatesNothingPerStep) {
  std::size_t steps = 0;
  const long n = allocations_per_batch(manifest("a-pois", "linear-policy"), steps);
  EXPECT_GT(steps, 600u);
  EXPECT_LE(n, 4) << n << " allocations for " << steps << " steps";
}

TEST(HotPath, TheCounterSeesAllocations) {
  counting = true;
  allocations = 0;
  std::unique_ptr<Eigen::VectorXd> v(new Eigen::VectorXd(1000));
  counting = false;
  EXPECT_GE(allocations.load(), 2);  // the object and its coefficients
}
