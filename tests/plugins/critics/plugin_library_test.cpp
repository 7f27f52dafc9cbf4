// The built critics library exports its value functions, and its factories create them.
#include <gtest/gtest.h>

#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <pois/plugin.hpp>
#include <string>

namespace {

boost::dll::shared_library load(const std::string& name) {
  const char* dir = std::getenv("POIS_PLUGIN_PATH");
  if (!dir) throw std::runtime_error("POIS_PLUGIN_PATH is not set");
  return boost::dll::shared_library(std::filesystem::path(dir) / ("pois-" + name + ".so"),
                                    boost::dll::load_mode::rtld_now);
}

}  // namespace

TEST(CriticsPluginLibrary, ExportsAndCreatesEveryValueFunction) {
  const auto lib = load("critics");
  EXPECT_EQ(std::string(lib.get_alias<pois::plugin::AbiTagFunction>(pois::plugin::abi_alias)()),
            pois::abi_tag());
  pois::Context ctx;
  ctx.observation_space = pois::Box::unbounded(3);
  for (const char* ident : {"linear_feature", "mlp"}) {
    const auto* r = lib.get_alias<pois::plugin::RecordFunction>(
        pois::plugin::alias_name(pois::Kind::value_function, ident))();
    ASSERT_NE(r, nullptr) << ident;
    EXPECT_EQ(r->kind, pois::Kind::value_function) << ident;
    const pois::ParamSchema schema = r->schema();
    for (const auto& spec : schema.specs()) {
      EXPECT_TRUE(spec.default_value.has_value()) << ident << "." << spec.name;
      EXPECT_FALSE(spec.description.empty()) << ident << "." << spec.name;
    }
    std::unique_ptr<pois::Component> c(r->create(pois::Params::defaults(schema), ctx));
    auto* v = dynamic_cast<pois::ValueFunction*>(c.get());
    ASSERT_NE(v, nullptr) << ident;
    // Fit and predict through the interface: a constant target is learnt.
    Eigen::MatrixXd obs = Eigen::MatrixXd::Random(3, 200);
    Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(200, 0, 199), y = Eigen::VectorXd::Constant(200, 2.5);
    pois::Rng rng(1);
    v->fit(obs, t, y, rng);
    Eigen::VectorXd values(200);
    v->predict(obs, t, values);
    EXPECT_NEAR(values.mean(), 2.5, 0.05) << ident;
  }
}
