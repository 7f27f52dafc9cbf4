// P-POIS learns the Box2D cart-pole from the paper manifest (apps/manifests/paper/
// cartpole-ppois.toml), driven through the framework API as `pois run` drives it.
// The paper reaches about 5000 within about 3e3 trajectories; over seeds 1 to 10, after 50
// iterations (5e3 trajectories), the median of the last batch's mean return must be at least
// 4900 and at least 7 seeds must be at 4500 or more (about one seed in eight learns slowly).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "manifest/document.hpp"
#include "manifest/resolve.hpp"
#include "run/experiment.hpp"
#include "run/run_loop.hpp"

namespace fs = std::filesystem;

namespace {

// Keeps the first and the last iteration's batch mean return.
class ReturnRecorder : public pois::RunObserver {
 public:
  void on_iteration(const pois::IterationRecord& r) override {
    if (r.iteration == 1) first = r.return_mean;
    last_iteration = r.iteration;
    last = r.return_mean;
  }
  double first = 0, last = 0;
  std::size_t last_iteration = 0;
};

struct SeedResult {
  std::uint64_t seed = 0;
  std::size_t iteration = 0;
  double return_mean = 0;
  double first_return_mean = 0;
};

SeedResult run_seed(const fs::path& manifest, std::uint64_t seed, const fs::path& out) {
  pois::ManifestDocument doc = pois::ManifestDocument::parse_file(manifest);
  doc.apply_override("run.seed=" + std::to_string(seed));
  doc.apply_override("run.threads=2");
  pois::Registry registry(pois::plugin_directories(doc));  // outlives everything made from its libraries
  pois::ResolvedManifest resolved = pois::resolve_manifest(doc, registry);
  pois::Experiment experiment(resolved);
  experiment.set_output_directory(out.string());
  ReturnRecorder recorder;
  const pois::RunOutcome outcome = pois::run_experiment(experiment, out, &recorder);
  EXPECT_EQ(outcome.status, "complete") << outcome.error;
  return {seed, recorder.last_iteration, recorder.last, recorder.first};
}

TEST(Box2dLearning, PPoisCartPoleReachesThePaperReturnWithin50Iterations) {
  const fs::path manifest = fs::path(POIS_PAPER_MANIFEST_DIR) / "cartpole-ppois.toml";
  const fs::path root = fs::temp_directory_path() / ("pois-box2d-learning-" + std::to_string(::getpid()));
  std::vector<SeedResult> results;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    results.push_back(run_seed(manifest, seed, root / ("seed-" + std::to_string(seed))));
    const SeedResult& r = results.back();
    std::printf("seed %2llu: iteration 1 mean return %8.1f, iteration %zu mean return %8.1f\n",
                static_cast<unsigned long long>(r.seed), r.first_return_mean, r.iteration, r.return_mean);
    std::fflush(stdout);
    EXPECT_EQ(r.iteration, 50u) << "the manifest's run.iterations is the paper's 50";
  }
  fs::remove_all(root);

  std::vector<double> last;
  for (const auto& r : results) last.push_back(r.return_mean);
  std::sort(last.begin(), last.end());
  const double median = 0.5 * (last[4] + last[5]);
  const auto good = std::count_if(last.begin(), last.end(), [](double v) { return v >= 4500.0; });
  std::printf("median %.1f, seeds at 4500 or more: %td of 10\n", median, good);
  EXPECT_GE(median, 4900.0);
  EXPECT_GE(good, 7);
  // The runs did learn: a random linear controller earns about 100 at iteration 1.
  for (const auto& r : results) EXPECT_LT(r.first_return_mean, 4500.0) << "seed " << r.seed;
}

}  // namespace
