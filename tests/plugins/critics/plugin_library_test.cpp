// The built critics library, loaded as the host loads it: both value functions are listed
// with documented defaults, and made through the factory and the host's guard they work.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include <pois/value_function_fit.hpp>
#include "core/errors.hpp"
#include "registry/guarded.hpp"
#include "registry/registry.hpp"

TEST(CriticsPluginLibrary, ListsAndCreatesEveryValueFunction) {
  pois::Registry registry;  // finds pois-critics.so through POIS_PLUGIN_PATH
  const auto lib = registry.load("critics");
  pois::Context ctx;
  ctx.observation_space = pois::Box::unbounded(3);
  std::vector<std::string> names;
  for (const auto& info : lib->components()) {
    names.push_back(info.name);
    EXPECT_EQ(info.kind, pois::Kind::value_function) << info.name;
    for (const auto& spec : info.schema.specs()) {
      EXPECT_TRUE(spec.default_value.has_value()) << info.name << "." << spec.name;
      EXPECT_FALSE(spec.description.empty()) << info.name << "." << spec.name;
    }
    auto v = std::static_pointer_cast<pois::ValueFunction>(guard_component(
        info.kind, lib->create(info, pois::Params::defaults(info.schema), ctx), "critics/" + info.name));
    // A constant target is learnt.
    Eigen::MatrixXd obs = Eigen::MatrixXd::Random(3, 200);
    Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(200, 0, 199), y = Eigen::VectorXd::Constant(200, 2.5);
    pois::Rng rng(1);
    pois::fit_in_one_block(*v, obs, t, y, rng);
    Eigen::VectorXd values(200);
    v->predict(obs, t, values);
    EXPECT_NEAR(values.mean(), 2.5, 0.05) << info.name;
    // A wrong shape is a ComponentError naming the component.
    try {
      v->predict(obs, t.head(10), values);
      FAIL() << info.name << ": expected an error";
    } catch (const pois::ComponentError& e) {
      EXPECT_EQ(e.origin(), "critics/" + info.name);
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{"linear-feature", "mlp"}));
}
