// A whole run is the same for any number of threads and lanes: every progress
// number except the timings, and the final parameters, are bit-identical for
// run.threads 1, 2, 3 and run.lanes 1, 5, 16, for a P-POIS and an A-POIS manifest and
// each baseline (PGPE with symmetric sampling too).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "manifest_run.hpp"

namespace {

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

// progress.csv rows without the timing columns.
std::vector<std::string> progress_without_timings(const std::filesystem::path& file) {
  const auto& columns = pois::progress_columns();
  std::ifstream in(file);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) {
    std::stringstream cells(line);
    std::string cell, kept;
    for (std::size_t c = 0; std::getline(cells, cell, ','); ++c) {
      const std::string& name = c < columns.size() ? columns[c] : std::string("?");
      if (name == "wall_s" || name == "sample_s" || name == "optimize_s") continue;
      kept += cell + ",";
    }
    rows.push_back(kept);
  }
  return rows;
}

struct Observed {
  std::vector<pois::IterationRecord> records;
  std::vector<std::string> progress;
  Eigen::VectorXd parameters;
};

Observed run(const std::string& manifest, const std::vector<std::string>& shape, int threads, int lanes) {
  std::vector<std::string> overrides = shape;
  overrides.push_back("run.threads=" + std::to_string(threads));
  overrides.push_back("run.lanes=" + std::to_string(lanes));
  pois::testing::ScratchDirectory dir;
  const pois::testing::ManifestRun r =
      pois::testing::run_manifest(pois::testing::manifest_path(manifest), overrides, &dir.path());
  EXPECT_EQ(r.outcome.status, "complete") << r.outcome.error;
  return {r.records, progress_without_timings(dir.path() / "progress.csv"), r.final_parameters};
}

void expect_same(const Observed& a, const Observed& b) {
  ASSERT_EQ(a.records.size(), b.records.size());
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    SCOPED_TRACE("iteration " + std::to_string(i + 1));
    const pois::IterationRecord &x = a.records[i], &y = b.records[i];
    EXPECT_EQ(x.episodes, y.episodes);
    EXPECT_EQ(x.timesteps, y.timesteps);
    EXPECT_EQ(bits(x.return_mean), bits(y.return_mean)) << x.return_mean << " vs " << y.return_mean;
    EXPECT_EQ(bits(x.return_std), bits(y.return_std));
    EXPECT_EQ(bits(x.return_min), bits(y.return_min));
    EXPECT_EQ(bits(x.return_max), bits(y.return_max));
    const pois::IterationReport &p = x.report, &q = y.report;
    EXPECT_EQ(bits(p.bound), bits(q.bound)) << p.bound << " vs " << q.bound;
    EXPECT_EQ(bits(p.bound_start), bits(q.bound_start));
    EXPECT_EQ(bits(p.estimate), bits(q.estimate));
    EXPECT_EQ(bits(p.divergence), bits(q.divergence));
    EXPECT_EQ(bits(p.ess), bits(q.ess));
    EXPECT_EQ(bits(p.gradient_norm), bits(q.gradient_norm));
    EXPECT_EQ(bits(p.step_size), bits(q.step_size));
    EXPECT_EQ(p.offline_iterations, q.offline_iterations);
    EXPECT_EQ(p.evaluations, q.evaluations);
    EXPECT_EQ(p.rollbacks, q.rollbacks);
  }
  EXPECT_EQ(a.progress, b.progress);
  ASSERT_EQ(a.parameters.size(), b.parameters.size());
  for (Eigen::Index k = 0; k < a.parameters.size(); ++k)
    EXPECT_EQ(bits(a.parameters(k)), bits(b.parameters(k))) << "parameter " << k;
}

void expect_invariant(const std::string& manifest, const std::vector<std::string>& shape) {
  const Observed reference = run(manifest, shape, 1, 1);
  ASSERT_FALSE(reference.records.empty());
  // The runs must have moved, or identical parameters would prove nothing.
  EXPECT_GT(reference.records.front().report.step_size, 0.0);
  ASSERT_EQ(reference.progress.size(), reference.records.size() + 1);  // header + rows
  for (int threads : {1, 2, 3})
    for (int lanes : {1, 5, 16}) {
      if (threads == 1 && lanes == 1) continue;
      SCOPED_TRACE("threads " + std::to_string(threads) + ", lanes " + std::to_string(lanes));
      expect_same(reference, run(manifest, shape, threads, lanes));
    }
}

TEST(RunInvariance, PPoisIsTheSameForAnyThreadsAndLanes) {
  expect_invariant("cartpole-classic-ppois.toml", {"run.iterations=3", "run.episodes=40", "run.horizon=200"});
}

TEST(RunInvariance, APoisIsTheSameForAnyThreadsAndLanes) {
  expect_invariant("cartpole-classic-apois.toml", {"run.iterations=3", "run.episodes=40", "run.horizon=200"});
}

TEST(RunInvariance, ReinforceIsTheSameForAnyThreadsAndLanes) {
  expect_invariant("baselines/cartpole-classic-reinforce.toml",
                   {"run.iterations=3", "run.episodes=40", "run.horizon=200"});
  expect_invariant("baselines/cartpole-classic-reinforce.toml",
                   {"run.iterations=3", "run.episodes=40", "run.horizon=200", "algorithm.baseline=value"});
}

TEST(RunInvariance, PgpeIsTheSameForAnyThreadsAndLanes) {
  expect_invariant("baselines/cartpole-classic-pgpe.toml",
                   {"run.iterations=3", "run.episodes=40", "run.horizon=200", "algorithm.symmetric=true"});
}

TEST(RunInvariance, TrpoIsTheSameForAnyThreadsAndLanes) {
  expect_invariant("baselines/cartpole-classic-trpo.toml",
                   {"run.iterations=3", "run.episodes=40", "run.horizon=200"});
}

TEST(RunInvariance, PpoIsTheSameForAnyThreadsAndLanes) {
  expect_invariant("baselines/cartpole-classic-ppo.toml",
                   {"run.iterations=3", "run.episodes=40", "run.horizon=200"});
}

}  // namespace
