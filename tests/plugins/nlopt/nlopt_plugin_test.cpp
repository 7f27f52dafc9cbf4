// The built plugin library exports the optimizer and creates working instances.
#include <gtest/gtest.h>

#include <vector>  // before Boost.DLL under BOOST_DLL_USE_STD_FS

#include <algorithm>
#include <boost/dll/library_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <memory>
#include <stdexcept>
#include <string>

#include "pois/plugin.hpp"

namespace {

const char* const plugin_file = POIS_NLOPT_PLUGIN_FILE;

TEST(NloptPlugin, ListsTheOptimizerInThePoisSection) {
  boost::dll::library_info info(plugin_file);
  const std::vector<std::string> symbols = info.symbols(pois::plugin::section);
  EXPECT_NE(
      std::find(symbols.begin(), symbols.end(), pois::plugin::alias_name(pois::Kind::optimizer, "optimizer")),
      symbols.end());
}

TEST(NloptPlugin, CreatesAnOptimizerAndRefusesBadCombinations) {
  boost::dll::shared_library lib(plugin_file, boost::dll::load_mode::rtld_now);
  auto& record_fn = lib.get_alias<pois::plugin::RecordFunction>(
      pois::plugin::alias_name(pois::Kind::optimizer, "optimizer"));
  const pois::plugin::ComponentRecord* record = record_fn();
  ASSERT_NE(record, nullptr);
  EXPECT_EQ(record->kind, pois::Kind::optimizer);
  EXPECT_STREQ(record->identifier, "optimizer");
  const pois::ParamSchema schema = record->schema();
  ASSERT_NE(schema.find("algorithm"), nullptr);
  ASSERT_NE(schema.find("d_max"), nullptr);

  pois::Params params = pois::Params::defaults(schema);
  {
    std::unique_ptr<pois::Component> c(record->create(params, pois::Context{}));
    EXPECT_NE(dynamic_cast<pois::Optimizer*>(c.get()), nullptr);
  }
  params.set("mode", std::string("trust-region"));  // with the default lbfgs
  bool refused = false;
  try {
    std::unique_ptr<pois::Component> c(record->create(params, pois::Context{}));
  } catch (const std::invalid_argument& e) {
    refused = std::string(e.what()).find("'algorithm'") != std::string::npos;
  }
  EXPECT_TRUE(refused);
}

}  // namespace
