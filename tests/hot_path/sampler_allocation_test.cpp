// The sampling hot path allocates nothing per step, in the host and in the plugins (the
// executable exports the counting malloc, so the plugins it loads call it too): a
// whole batch of tens of thousands of steps may allocate only a handful of per-iteration
// buffers (the batch's step matrices when the number of steps changes).
#include <gtest/gtest.h>

#include <memory>

#include "allocation_counter.hpp"
#include "manifest/document.hpp"
#include "manifest/resolve.hpp"
#include "run/experiment.hpp"

namespace {

std::string manifest(const std::string& algorithm, const std::string& policy) {
  return "[run]\nseed = 4\nepisodes = 60\nhorizon = 400\nthreads = 1\nlanes = 8\n\n"
         "[algorithm]\nname = \"" +
         algorithm +
         "\"\n\n"
         "[environment]\nplugin = \"analytic\"\ncomponent = \"cartpole-classic\"\n\n"
         "[policy]\nplugin = \"gaussian\"\ncomponent = \"" +
         policy + "\"\n";
}

// Allocations during the third batch of a run at fixed parameters.
long allocations_per_batch(const std::string& text, std::size_t& steps) {
  auto doc = pois::ManifestDocument::parse_string(text, "hot-path.toml", ".");
  pois::Registry registry(pois::plugin_directories(doc));
  auto resolved = pois::resolve_manifest(doc, registry);
  pois::Experiment experiment(resolved);
  const Eigen::VectorXd x = experiment.algorithm().parameters();
  experiment.sampler().collect(0, x, experiment.batch());
  experiment.sampler().collect(1, x, experiment.batch());
  const long n =
      pois::testing::count_allocations([&] { experiment.sampler().collect(2, x, experiment.batch()); });
  steps = experiment.batch().timesteps();
  return n;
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
  std::unique_ptr<Eigen::VectorXd> v;
  EXPECT_GE(pois::testing::count_allocations([&] { v = std::make_unique<Eigen::VectorXd>(1000); }), 2);
}
