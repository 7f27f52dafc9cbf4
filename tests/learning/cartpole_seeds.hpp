// Ten seeds of a cart-pole manifest. The measure is the undiscounted mean return of the
// last iteration's behavioural batch (progress.csv's return_mean), as in the paper's curves.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "manifest_run.hpp"

namespace pois::testing {

struct SeedResults {
  std::vector<double> last;  // return_mean of the last iteration, per seed
  double median() const {
    std::vector<double> v = last;
    std::sort(v.begin(), v.end());
    const std::size_t k = v.size();
    return k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]);
  }
  int at_least(double threshold) const {
    return static_cast<int>(
        std::count_if(last.begin(), last.end(), [&](double r) { return r >= threshold; }));
  }
};

// Appended piecewise: GCC 12's -Wrestrict misfires on "literal" + std::string at -O2.
inline std::string setting(const char* key, int value) {
  std::string s(key);
  s.append("=").append(std::to_string(value));
  return s;
}

inline SeedResults learn_cartpole(const std::string& manifest, int iterations) {
  SeedResults results;
  for (int seed = 1; seed <= 10; ++seed) {
    const pois::testing::ManifestRun run = pois::testing::run_manifest(
        pois::testing::manifest_path(manifest),
        {"run.threads=2", setting("run.seed", seed), setting("run.iterations", iterations)});
    EXPECT_EQ(run.outcome.status, "complete") << run.outcome.error;
    EXPECT_EQ(run.records.size(), static_cast<std::size_t>(iterations));
    if (run.records.empty()) {
      results.last.push_back(0.0);
      continue;
    }
    std::string curve;
    for (const auto& r : run.records)
      curve.append(" ").append(std::to_string(static_cast<int>(r.return_mean + 0.5)));
    std::printf("%s seed %2d: last %.2f  curve%s\n", manifest.c_str(), seed, run.records.back().return_mean,
                curve.c_str());
    std::fflush(stdout);
    results.last.push_back(run.records.back().return_mean);
  }
  std::printf("%s: median %.2f, %d of 10 seeds >= 450\n", manifest.c_str(), results.median(),
              results.at_least(450.0));
  return results;
}

}  // namespace pois::testing
