// The built-in algorithms as the host sees them: records of the pois and baselines
// plugins, found by name over the search directories, created through their libraries.
#include <gtest/gtest.h>

#include <algorithm>

#include "parabolic_line_search.hpp"
#include "pois/algorithm.hpp"
#include "registry/registry.hpp"
#include "renyi_divergence.hpp"
#include "toy_problems.hpp"

namespace {

const pois::SlotInfo* slot(const pois::AlgorithmInfo& info, const std::string& name) {
  for (const auto& s : info.slots)
    if (s.name == name) return &s;
  return nullptr;
}

// The library that serves `name` to a manifest naming no plugin.
std::shared_ptr<pois::PluginLibrary> library_of(pois::Registry& registry, const std::string& name) {
  const auto libraries = registry.algorithm_libraries(name);
  if (libraries.empty()) return nullptr;
  return registry.load(libraries.front().string());
}

TEST(AlgorithmPlugins, TheSevenAlgorithmsAreRegisteredByTheirFamilies) {
  pois::Registry registry;
  for (const char* name : {"p-pois", "n-pois", "a-pois"}) {
    auto lib = library_of(registry, name);
    ASSERT_NE(lib, nullptr) << name;
    EXPECT_EQ(lib->name(), "pois") << name;
  }
  for (const char* name : {"reinforce", "pgpe", "trpo", "ppo"}) {
    auto lib = library_of(registry, name);
    ASSERT_NE(lib, nullptr) << name;
    EXPECT_EQ(lib->name(), "baselines") << name;
  }
  EXPECT_TRUE(registry.algorithm_libraries("nope").empty());
  const auto names = registry.algorithm_names();
  EXPECT_EQ(names.size(), 7u);
}

TEST(AlgorithmPlugins, PPoisAndAPoisDeclareTheirSlots) {
  pois::Registry registry;
  const pois::AlgorithmInfo* p = library_of(registry, "p-pois")->find_algorithm("p-pois");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->behaviour, pois::Behaviour::parameter_based);
  ASSERT_NE(slot(*p, "policy"), nullptr);
  EXPECT_EQ(slot(*p, "policy")->kinds, std::vector<pois::Kind>{pois::Kind::controller});
  EXPECT_TRUE(slot(*p, "policy")->default_component.empty());
  ASSERT_NE(slot(*p, "hyperpolicy"), nullptr);
  EXPECT_EQ(slot(*p, "hyperpolicy")->default_component, "diagonal-gaussian");
  EXPECT_EQ(slot(*p, "divergence")->default_plugin, "gaussian");
  EXPECT_EQ(slot(*p, "divergence")->default_component, "renyi");
  const auto& step_kinds = slot(*p, "step")->kinds;
  EXPECT_NE(std::find(step_kinds.begin(), step_kinds.end(), pois::Kind::optimizer), step_kinds.end());
  EXPECT_EQ(slot(*p, "step")->default_component, "parabolic");

  const pois::AlgorithmInfo* a = library_of(registry, "a-pois")->find_algorithm("a-pois");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->behaviour, pois::Behaviour::action_based);
  EXPECT_EQ(slot(*a, "policy")->kinds, std::vector<pois::Kind>{pois::Kind::action_policy});
  EXPECT_EQ(slot(*a, "hyperpolicy"), nullptr);
  EXPECT_EQ(slot(*a, "step")->default_plugin, "linesearch");
}

TEST(AlgorithmPlugins, SchemasDeclareEveryOptionWithReferenceDefaults) {
  pois::Registry registry;
  const auto& p = library_of(registry, "p-pois")->find_algorithm("p-pois")->schema;
  const auto& a = library_of(registry, "a-pois")->find_algorithm("a-pois")->schema;
  for (const char* name : {"delta", "bound", "estimator", "center_returns", "max_offline_iterations",
                           "gradient_tolerance", "improvement_tolerance", "natural_gradient"}) {
    ASSERT_NE(p.find(name), nullptr) << name;
    ASSERT_NE(a.find(name), nullptr) << name;
    EXPECT_TRUE(p.find(name)->default_value.has_value());
    EXPECT_FALSE(p.find(name)->description.empty());
  }
  EXPECT_NE(a.find("fisher_damping"), nullptr);
  EXPECT_NE(a.find("cg_iterations"), nullptr);
  const auto dp = pois::Params::defaults(p), da = pois::Params::defaults(a);
  EXPECT_EQ(dp.string("estimator"), "sn");
  EXPECT_EQ(da.string("estimator"), "is");
  EXPECT_FALSE(dp.boolean("center_returns"));
  EXPECT_TRUE(da.boolean("center_returns"));
  EXPECT_EQ(dp.integer("max_offline_iterations"), 100);
  EXPECT_EQ(da.integer("max_offline_iterations"), 10);
  EXPECT_TRUE(dp.boolean("natural_gradient"));
  EXPECT_FALSE(da.boolean("natural_gradient"));
  EXPECT_EQ(dp.string("bound"), "max-d2");
  EXPECT_NEAR(da.real("fisher_damping"), 1e-2, 1e-15);
  EXPECT_FALSE(p.find("delta")->check(pois::ParamValue(1.0)).empty());
  EXPECT_FALSE(p.find("bound")->check(pois::ParamValue(std::string("max-kl"))).empty());
}

// Integer settings are bounded by the type they are stored in, and by sensible limits:
// nothing is cut to 32 bits on the way in.
TEST(AlgorithmPlugins, IntegerSettingsAreBoundedByTheirType) {
  pois::Registry registry;
  const auto& ppo = library_of(registry, "ppo")->find_algorithm("ppo")->schema;
  const auto& trpo = library_of(registry, "trpo")->find_algorithm("trpo")->schema;
  for (const auto& [schema, name] : {std::pair{&ppo, "epochs"},
                                     {&ppo, "minibatch"},
                                     {&trpo, "cg_iterations"},
                                     {&trpo, "max_backtracks"}}) {
    const pois::ParamSpec* s = schema->find(name);
    ASSERT_NE(s, nullptr) << name;
    for (std::int64_t v : {std::int64_t{2147483648}, std::int64_t{4294967297}, std::int64_t{4294967326},
                           std::int64_t{1000000000000}, std::int64_t{-2147483648}})
      EXPECT_FALSE(s->check(pois::ParamValue(v)).empty()) << name << " = " << v;
    EXPECT_TRUE(s->check(pois::ParamValue(std::int64_t{1})).empty()) << name;
  }
}

TEST(AlgorithmPlugins, CreateWorkingAlgorithmsThroughTheirLibraries) {
  pois::Registry registry;
  auto nu = pois::testing::make_hyperpolicy(2);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  pois::linesearch_plugin::ParabolicLineSearch ls(2.0, 1e-4, 30);
  pois::AlgorithmComponents c;
  c.hyperpolicy = &nu;
  c.divergence = &d2;
  c.step_rule = &ls;
  c.initial_parameters = Eigen::VectorXd::Zero(4);
  auto lib = library_of(registry, "p-pois");
  const auto* info = lib->find_algorithm("p-pois");
  pois::Params settings = pois::Params::defaults(info->schema);
  settings.set("bound", std::string("std-ess"));
  auto alg = lib->create_algorithm(*info, settings, c);
  ASSERT_NE(alg, nullptr);
  EXPECT_EQ(alg->behaviour(), pois::Behaviour::parameter_based);
  EXPECT_EQ(alg->parameters(), c.initial_parameters);
  EXPECT_THROW(alg->set_parameters(Eigen::VectorXd::Zero(3)), std::invalid_argument);

  auto policy = pois::testing::make_policy(2, 1);
  pois::AlgorithmComponents ca;
  ca.policy = &policy;
  ca.divergence = &d2;
  ca.step_rule = &ls;
  ca.initial_parameters = Eigen::VectorXd::Zero(3);
  const auto* ainfo = lib->find_algorithm("a-pois");
  auto a = lib->create_algorithm(*ainfo, pois::Params::defaults(ainfo->schema), ca);
  EXPECT_EQ(a->behaviour(), pois::Behaviour::action_based);
  EXPECT_EQ(a->parameters().size(), 3);
}

}  // namespace
