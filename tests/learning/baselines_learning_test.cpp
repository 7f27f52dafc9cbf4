// The baselines learn, seeds 1-5, from the shipped manifests:
//   classic cart-pole, 100 iterations of N = 100, H = 500, linear policies: the median over
//   the seeds of the final batch's mean return is >= 450 (trpo, ppo, pgpe), >= 400 (reinforce);
//   LQG, 100 iterations: the median share of the gap J(K*) - J(K0) closed is >= 0.9, with
//   J in closed form (lqg_closed_form.hpp) for the deterministic mean policy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "lqg.hpp"
#include "lqg_closed_form.hpp"
#include "manifest_run.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<std::string> seed_overrides(int seed) {
  return {"run.seed=" + std::to_string(seed), "run.threads=2"};
}

[[maybe_unused]] double cartpole_median(const std::string& algorithm) {
  std::vector<double> finals;
  for (int seed = 1; seed <= 5; ++seed) {
    const pois::testing::ManifestRun run = pois::testing::run_manifest(
        pois::testing::manifest_path("baselines/cartpole-classic-" + algorithm + ".toml"),
        seed_overrides(seed));
    EXPECT_EQ(run.outcome.status, "complete") << run.outcome.error;
    EXPECT_EQ(run.records.size(), 100u);
    finals.push_back(run.records.empty() ? 0.0 : run.records.back().return_mean);
    std::printf("%s seed %d: final mean return %.1f\n", algorithm.c_str(), seed, finals.back());
  }
  return median(finals);
}

#if POIS_BASELINES_CARTPOLE
TEST(BaselinesLearning, ReinforceBalancesTheClassicCartPole) {
  EXPECT_GE(cartpole_median("reinforce"), 400.0);
}
TEST(BaselinesLearning, PgpeBalancesTheClassicCartPole) {
  EXPECT_GE(cartpole_median("pgpe"), 450.0);
}
TEST(BaselinesLearning, TrpoBalancesTheClassicCartPole) {
  EXPECT_GE(cartpole_median("trpo"), 450.0);
}
TEST(BaselinesLearning, PpoBalancesTheClassicCartPole) {
  EXPECT_GE(cartpole_median("ppo"), 450.0);
}
#else

// The gain is the first m x n entries of theta (linear-policy) or of rho's mean
// (linear-controller under a diagonal Gaussian), column-major, without bias.
[[maybe_unused]] Eigen::MatrixXd gain(const Eigen::VectorXd& x, Eigen::Index m, Eigen::Index n) {
  return Eigen::Map<const Eigen::MatrixXd>(x.data(), m, n);
}

[[maybe_unused]] double lqg_median_gap(const std::string& algorithm) {
  std::vector<double> shares;
  for (int seed = 1; seed <= 5; ++seed) {
    const pois::testing::ManifestRun run = pois::testing::run_manifest(
        pois::testing::manifest_path("baselines/lqg-" + algorithm + ".toml"), seed_overrides(seed));
    EXPECT_EQ(run.outcome.status, "complete") << run.outcome.error;
    const pois::analytic_plugin::Lqg task(run.manifest.find("environment")->params);
    const pois::analytic_plugin::LqgModel model = task.model();
    const Eigen::Index n = model.A.rows(), m = model.B.cols();
    const int horizon = static_cast<int>(run.manifest.run.horizon);
    const double gamma = run.manifest.run.gamma;
    const Eigen::MatrixXd none = Eigen::MatrixXd::Zero(m, m);
    const double j0 = pois::analytic_plugin::lqg_expected_return(model, gain(run.initial_parameters, m, n),
                                                                 none, horizon, gamma);
    const double j = pois::analytic_plugin::lqg_expected_return(model, gain(run.final_parameters, m, n), none,
                                                                horizon, gamma);
    const double jstar = pois::analytic_plugin::lqg_expected_return(
        model, pois::analytic_plugin::lqg_optimal_gain(model, gamma), none, horizon, gamma);
    EXPECT_GT(jstar - j0, 1.0) << "nothing to learn";
    shares.push_back((j - j0) / (jstar - j0));
    std::printf("%s seed %d: J0 %.3f J %.3f J* %.3f gap closed %.4f\n", algorithm.c_str(), seed, j0, j, jstar,
                shares.back());
  }
  return median(shares);
}

TEST(BaselinesLearning, EveryBaselineClosesTheLqgGap) {
  for (const std::string algorithm : {"reinforce", "pgpe", "trpo", "ppo"}) {
    SCOPED_TRACE(algorithm);
    EXPECT_GE(lqg_median_gap(algorithm), 0.9);
  }
}
#endif

}  // namespace
