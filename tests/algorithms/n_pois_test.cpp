// N-POIS: one group is P-POIS itself; each neuron group's surrogate is the full P-POIS
// surrogate with only that group moving; groupings come from the controller.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "diagonal_gaussian.hpp"
#include "linear_controller.hpp"
#include "mlp_controller.hpp"
#include "n_pois.hpp"
#include "p_pois.hpp"
#include "parabolic_line_search.hpp"
#include "renyi_divergence.hpp"
#include "toy_problems.hpp"

namespace {

pois::PoisSettings with_grouping(pois::PoisSettings s, const std::string& grouping) {
  s.grouping = grouping;
  return s;
}

using pois::gaussian_plugin::DiagonalGaussian;
using pois::gaussian_plugin::MlpController;

using pois::testing::spaces;

MlpController small_controller() {
  pois::Params p = pois::Params::defaults(MlpController::schema());
  p.set("hidden", std::vector<double>{4, 3});
  return MlpController(p, spaces(3, 2));  // 3*4+4 + 4*3+3 + 3*2+2 = 39 parameters
}

std::shared_ptr<pois::ParameterDistribution> hyperpolicy(std::size_t dim) {
  pois::Context c;
  c.parameter_dim = dim;
  return std::make_shared<DiagonalGaussian>(pois::Params::defaults(DiagonalGaussian::schema()), c);
}

struct Fixture {
  MlpController controller = small_controller();
  std::size_t d = controller.parameter_count();
  std::shared_ptr<pois::ParameterDistribution> nu = hyperpolicy(d);
  pois::gaussian_plugin::RenyiDivergence d2{2.0};
  pois::linesearch_plugin::ParabolicLineSearch ls{2.0, 1e-4, 30};
  Eigen::VectorXd opt;
  pois::Rng rng{81};

  Fixture() { opt = Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(d), -0.8, 0.8); }
  pois::AlgorithmComponents components(bool factory) {
    pois::AlgorithmComponents c;
    c.hyperpolicy = nu.get();
    c.divergence = &d2;
    c.step_rule = &ls;
    c.controller = &controller;
    if (factory) c.make_hyperpolicy = &hyperpolicy;
    pois::Rng init(5);
    c.initial_parameters = nu->initial_parameters(controller.initial_parameters(init));
    return c;
  }
  pois::Batch batch(const Eigen::VectorXd& rho, int n) {
    const auto reward = [&](const Eigen::VectorXd& t) { return 5.0 - (t - opt).squaredNorm() / 10.0; };
    return pois::testing::parameter_batch(*nu, rho, n, reward, 0.05, rng);
  }
};

double relative(double a, double b) {
  return std::abs(a - b) / std::max({1.0, std::abs(a), std::abs(b)});
}

TEST(NPois, OneGroupIsPPois) {
  for (pois::BoundKind bound : {pois::BoundKind::max_d2, pois::BoundKind::max_ess}) {
    Fixture f;
    pois::PoisSettings s = pois::n_pois_defaults();
    s.bound = bound;
    s.max_offline_iterations = 20;
    pois::NPois grouped(with_grouping(s, "all"), f.components(false));
    pois::PPois plain(s, f.components(false));
    ASSERT_EQ(grouped.groups(), 1u);
    for (int it = 0; it < 3; ++it) {
      const pois::Batch b = f.batch(plain.parameters(), 60);
      const pois::IterationReport rg = grouped.update(b);
      const pois::IterationReport rp = plain.update(b);
      EXPECT_EQ(grouped.parameters(), plain.parameters()) << "iteration " << it;
      EXPECT_EQ(rg.bound, rp.bound);
      EXPECT_EQ(rg.bound_start, rp.bound_start);
      EXPECT_EQ(rg.estimate, rp.estimate);
      EXPECT_EQ(rg.divergence, rp.divergence);
      EXPECT_EQ(rg.ess, rp.ess);
      EXPECT_EQ(rg.evaluations, rp.evaluations);
      EXPECT_GT(rg.bound, rg.bound_start);  // the phase did something to compare
    }
  }
}

TEST(NPois, AllGroupDivergenceAndBoundEqualPPoisSurrogate) {
  Fixture f;
  const pois::PoisSettings s = pois::n_pois_defaults();
  pois::NPois grouped(with_grouping(s, "all"), f.components(false));
  const Eigen::VectorXd rho = grouped.parameters();
  const pois::Batch b = f.batch(rho, 50);
  grouped.update(b);  // prepares the group surrogate at rho on b
  pois::PPoisSurrogate reference(*f.nu, f.d2, s);
  reference.prepare(rho, b.parameters, b.returns);
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd x = rho;
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += 0.05 * f.rng.normal();
    pois::SurrogatePoint pg, pr;
    ASSERT_TRUE(grouped.surrogate(0).evaluate(x, pg, pois::Derivatives::value_gradient_and_parts));
    ASSERT_TRUE(reference.evaluate(x, pr, pois::Derivatives::value_gradient_and_parts));
    EXPECT_EQ(pg.value, pr.value);
    EXPECT_EQ(pg.divergence, pr.divergence);
    EXPECT_EQ(pg.estimate, pr.estimate);
    EXPECT_EQ(pg.gradient, pr.gradient);
    EXPECT_EQ(pg.divergence_gradient, pr.divergence_gradient);
  }
}

// With only group m moving, the full surrogate's weights, d2 and bound are the group's:
// the other coordinates cancel in the weights and add 0 to D_2.
TEST(NPois, NeuronGroupSurrogateIsTheFullSurrogateWithOnlyTheGroupMoving) {
  Fixture f;
  pois::PoisSettings s = pois::n_pois_defaults();
  s.bound = pois::BoundKind::max_d2;
  pois::NPois grouped(with_grouping(s, "neuron"), f.components(true));
  ASSERT_EQ(grouped.groups(), 4u + 3 + 2);
  const Eigen::VectorXd rho = grouped.parameters();
  const pois::Batch b = f.batch(rho, 40);
  grouped.update(b);
  pois::PPoisSurrogate full(*f.nu, f.d2, s);
  full.prepare(rho, b.parameters, b.returns);
  for (std::size_t m = 0; m < grouped.groups(); ++m) {
    const auto& idx = grouped.rho_indices(m);
    ASSERT_EQ(idx.size(), 2 * grouped.block(m).size());
    Eigen::VectorXd xm(static_cast<Eigen::Index>(idx.size()));
    Eigen::VectorXd x = rho;
    for (std::size_t r = 0; r < idx.size(); ++r) {
      xm(static_cast<Eigen::Index>(r)) = rho(static_cast<Eigen::Index>(idx[r])) + 0.1 * f.rng.normal();
      x(static_cast<Eigen::Index>(idx[r])) = xm(static_cast<Eigen::Index>(r));
    }
    pois::SurrogatePoint pg, pf;
    ASSERT_TRUE(grouped.surrogate(m).evaluate(xm, pg, pois::Derivatives::value_and_gradient));
    ASSERT_TRUE(full.evaluate(x, pf, pois::Derivatives::value_and_gradient));
    EXPECT_LT(relative(pg.value, pf.value), 1e-10) << "group " << m;
    EXPECT_LT(relative(pg.estimate, pf.estimate), 1e-10) << "group " << m;
    EXPECT_LT(relative(pg.divergence, pf.divergence), 1e-10) << "group " << m;
    EXPECT_GT(pg.divergence, 1.0);
    for (std::size_t r = 0; r < idx.size(); ++r)
      EXPECT_NEAR(pg.gradient(static_cast<Eigen::Index>(r)), pf.gradient(static_cast<Eigen::Index>(idx[r])),
                  1e-9 * (1.0 + pf.gradient.norm()));
  }
}

TEST(NPois, GroupsLearnAConcaveQuadraticOnTheSameBatches) {
  for (const char* grouping : {"neuron", "layer"}) {
    Fixture f;
    pois::NPois alg(with_grouping(pois::n_pois_defaults(), grouping), f.components(true));
    const auto d = static_cast<Eigen::Index>(f.d);
    const double start = (alg.parameters().head(d) - f.opt).norm();
    for (int it = 0; it < 30; ++it) {
      const pois::IterationReport r = alg.update(f.batch(alg.parameters(), 100));
      ASSERT_TRUE(alg.parameters().allFinite());
      EXPECT_GE(r.bound, r.bound_start - 1e-12);
    }
    EXPECT_LT((alg.parameters().head(d) - f.opt).norm(), 0.6 * start) << grouping;
  }
}

TEST(NPois, RefusesGroupingsTheControllerDoesNotDeclare) {
  Fixture f;
  pois::Params lp = pois::Params::defaults(pois::gaussian_plugin::LinearController::schema());
  pois::gaussian_plugin::LinearController linear(lp, spaces(3, 2));
  auto nu = hyperpolicy(linear.parameter_count());
  pois::AlgorithmComponents c;
  c.hyperpolicy = nu.get();
  c.divergence = &f.d2;
  c.step_rule = &f.ls;
  c.controller = &linear;
  c.make_hyperpolicy = &hyperpolicy;
  c.initial_parameters =
      nu->initial_parameters(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(linear.parameter_count())));
  try {
    pois::NPois alg(with_grouping(pois::n_pois_defaults(), "neuron"), c);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("offers \"all\""), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(pois::NPois(with_grouping(pois::n_pois_defaults(), "all"), c));
  c.controller = nullptr;
  EXPECT_THROW(pois::NPois(with_grouping(pois::n_pois_defaults(), "all"), c), std::invalid_argument);
  // Several groups need the factory.
  auto c2 = f.components(false);
  EXPECT_THROW(pois::NPois(with_grouping(pois::n_pois_defaults(), "layer"), c2), std::invalid_argument);
}

}  // namespace
