// P-POIS and A-POIS on the LQG manifests close most of the gap between the initial and
// the optimal expected return, both computed in closed form (lqg_closed_form.hpp) for
// the deterministic mean policy: the hyperpolicy's mean gain, or the action policy's
// mean gain.
#include <gtest/gtest.h>

#include <cstdio>

#include "lqg.hpp"
#include "lqg_closed_form.hpp"
#include "manifest_run.hpp"

namespace {

using pois::analytic_plugin::lqg_expected_return;

struct GapClosed {
  double initial = 0, learned = 0, optimal = 0;
  double share() const { return (learned - initial) / (optimal - initial); }
};

// Both layouts start with the m x n gain, column-major: the hyperpolicy's rho = [mu; log
// sigma] with mu = vec(K) (linear-controller without bias), and the linear policy's theta
// = [vec(K); log sigma] (linear-policy without bias).
Eigen::MatrixXd gain(const Eigen::VectorXd& x, Eigen::Index m, Eigen::Index n) {
  return Eigen::Map<const Eigen::MatrixXd>(x.data(), m, n);
}

GapClosed learn(const std::string& manifest) {
  const pois::testing::ManifestRun run =
      pois::testing::run_manifest(pois::testing::manifest_path(manifest), {"run.threads=2"});
  EXPECT_EQ(run.outcome.status, "complete") << run.outcome.error;
  const pois::analytic_plugin::Lqg task(run.manifest.find("environment")->params);
  const pois::analytic_plugin::LqgModel model = task.model();
  const Eigen::Index n = model.A.rows(), m = model.B.cols();
  const int horizon = static_cast<int>(run.manifest.run.horizon);
  const double gamma = run.manifest.run.gamma;
  const Eigen::MatrixXd no_noise = Eigen::MatrixXd::Zero(m, m);

  GapClosed g;
  g.initial = lqg_expected_return(model, gain(run.initial_parameters, m, n), no_noise, horizon, gamma);
  g.learned = lqg_expected_return(model, gain(run.final_parameters, m, n), no_noise, horizon, gamma);
  g.optimal = lqg_expected_return(model, pois::analytic_plugin::lqg_optimal_gain(model, gamma), no_noise,
                                  horizon, gamma);
  std::printf("%s: J(initial) %.4f  J(learned) %.4f  J(K*) %.4f  gap closed %.4f\n", manifest.c_str(),
              g.initial, g.learned, g.optimal, g.share());
  std::printf("  learned gain %s\n",
              [&] {
                std::string s;
                const Eigen::MatrixXd k = gain(run.final_parameters, m, n);
                for (Eigen::Index i = 0; i < k.size(); ++i) s += std::to_string(k(i)) + " ";
                return s;
              }()
                  .c_str());
  EXPECT_GT(g.optimal - g.initial, 1.0) << "the closed forms leave nothing to learn";
  return g;
}

TEST(LqgLearning, PPoisClosesTheGapToTheOptimalGain) {
  const GapClosed g = learn("lqg-ppois.toml");
  EXPECT_GE(g.share(), 0.95) << "J0 " << g.initial << " J " << g.learned << " J* " << g.optimal;
}

TEST(LqgLearning, APoisClosesTheGapToTheOptimalGain) {
  const GapClosed g = learn("lqg-apois.toml");
  EXPECT_GE(g.share(), 0.95) << "J0 " << g.initial << " J " << g.learned << " J* " << g.optimal;
}

}  // namespace
