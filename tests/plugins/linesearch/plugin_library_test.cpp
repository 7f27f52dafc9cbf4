// The built plugin library exports every step rule and its factory creates working objects.
#include <gtest/gtest.h>

#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <pois/plugin.hpp>
#include <string>

namespace {

TEST(LinesearchPluginLibrary, ExportsAndCreatesEveryStepRule) {
  const char* dir = std::getenv("POIS_PLUGIN_PATH");
  ASSERT_NE(dir, nullptr);
  const boost::dll::shared_library lib(std::filesystem::path(dir) / "pois-linesearch.so",
                                       boost::dll::load_mode::rtld_now);
  for (const char* ident : {"parabolic", "fixed", "adam"}) {
    const auto* r =
        lib.get_alias<pois::plugin::RecordFunction>(pois::plugin::alias_name(pois::Kind::step_rule, ident))();
    ASSERT_NE(r, nullptr) << ident;
    EXPECT_EQ(r->kind, pois::Kind::step_rule);
    const pois::ParamSchema schema = r->schema();
    for (const auto& spec : schema.specs())
      EXPECT_TRUE(spec.default_value.has_value()) << ident << "." << spec.name;
    std::unique_ptr<pois::Component> c(r->create(pois::Params::defaults(schema), pois::Context{}));
    EXPECT_NE(dynamic_cast<pois::StepRule*>(c.get()), nullptr) << ident;
  }
}

}  // namespace
