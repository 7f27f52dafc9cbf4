// The built plugin library exports every component and its factory creates working objects.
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

const pois::plugin::ComponentRecord* record(const boost::dll::shared_library& lib, pois::Kind kind,
                                            const std::string& ident) {
  auto& fn = lib.get_alias<pois::plugin::RecordFunction>(pois::plugin::alias_name(kind, ident));
  return fn();
}

TEST(GaussianPluginLibrary, ExportsAndCreatesEveryComponent) {
  const auto lib = load("gaussian");
  EXPECT_EQ(std::string(lib.get_alias<pois::plugin::AbiTagFunction>(pois::plugin::abi_alias)()),
            pois::abi_tag());
  pois::Context ctx;
  ctx.observation_space = pois::Box::unbounded(3);
  ctx.action_space = pois::Box::symmetric(2, 1.0);
  ctx.parameter_dim = 4;
  const struct {
    const char* ident;
    pois::Kind kind;
  } expected[] = {{"linear_policy", pois::Kind::action_policy},
                  {"linear_controller", pois::Kind::controller},
                  {"diagonal_gaussian", pois::Kind::parameter_distribution},
                  {"renyi", pois::Kind::divergence},
                  {"kl", pois::Kind::divergence}};
  for (const auto& e : expected) {
    const auto* r = record(lib, e.kind, e.ident);
    ASSERT_NE(r, nullptr) << e.ident;
    EXPECT_EQ(r->kind, e.kind) << e.ident;
    const pois::ParamSchema schema = r->schema();
    for (const auto& spec : schema.specs()) {
      EXPECT_TRUE(spec.default_value.has_value()) << e.ident << "." << spec.name;
      EXPECT_FALSE(spec.description.empty()) << e.ident << "." << spec.name;
    }
    std::unique_ptr<pois::Component> c(r->create(pois::Params::defaults(schema), ctx));
    ASSERT_NE(c, nullptr) << e.ident;
  }
  std::unique_ptr<pois::Component> c(
      record(lib, pois::Kind::divergence, "renyi")
          ->create(pois::Params::defaults(record(lib, pois::Kind::divergence, "renyi")->schema()), ctx));
  auto* d = dynamic_cast<pois::Divergence*>(c.get());
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->order(), 2.0);
  EXPECT_EQ(d->family(), pois::diagonal_gaussian);
}

}  // namespace
