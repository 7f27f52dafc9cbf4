// The built plugin library, loaded the way the host loads it: five registered
// environments whose factories build the same tasks the components library tests.
#include <gtest/gtest.h>

#include <vector>  // before boost/dll under BOOST_DLL_USE_STD_FS

#include <boost/dll/shared_library.hpp>
#include <cstdint>
#include <memory>
#include <string>

#include "cartpole.hpp"
#include "pois/plugin.hpp"

namespace {

const pois::plugin::ComponentRecord* record(boost::dll::shared_library& lib, const std::string& name) {
  const std::string alias = pois::plugin::alias_name(pois::Kind::environment, name);
  if (!lib.has(alias)) return nullptr;
  return lib.get_alias<pois::plugin::RecordFunction>(alias)();
}

}  // namespace

TEST(Box2dPlugin, RegistersTheFiveTasks) {
  boost::dll::shared_library lib(POIS_BOX2D_PLUGIN_FILE, boost::dll::load_mode::rtld_now);
  for (const char* name :
       {"cartpole", "inverted_pendulum", "mountain_car", "acrobot", "double_inverted_pendulum"}) {
    const auto* r = record(lib, name);
    ASSERT_NE(r, nullptr) << name;
    EXPECT_EQ(r->kind, pois::Kind::environment) << name;
    EXPECT_EQ(std::string(r->identifier), name);
    EXPECT_FALSE(r->schema().specs().empty()) << name;
  }
  EXPECT_EQ(record(lib, "swimmer"), nullptr);
}

TEST(Box2dPlugin, CreatedCartPoleMatchesTheTask) {
  boost::dll::shared_library lib(POIS_BOX2D_PLUGIN_FILE, boost::dll::load_mode::rtld_now);
  const auto* r = record(lib, "cartpole");
  ASSERT_NE(r, nullptr);
  const pois::Params params = pois::Params::defaults(r->schema());
  pois::Context ctx;
  ctx.lanes = 2;
  std::unique_ptr<pois::Component> component(r->create(params, ctx));
  auto* env = dynamic_cast<pois::Environment*>(component.get());
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->lanes(), 2u);
  EXPECT_EQ(env->observation_space().dim(), 4u);
  ASSERT_EQ(env->action_space().dim(), 1u);
  EXPECT_EQ(env->action_space().low[0], -1.0);
  EXPECT_EQ(env->action_space().high[0], 1.0);

  pois::box2d_plugin::CartPole direct(params);
  pois::Rng rngs[2] = {pois::Rng(11), pois::Rng(12)};
  pois::Rng direct_rng(12);
  double obs[8], direct_obs[4], rewards[2];
  std::uint8_t terminals[2];
  const std::uint8_t active[2] = {0, 1};
  env->reset(1, rngs[1], obs + 4);
  direct.reset(direct_rng, direct_obs);
  const double actions[2] = {0.0, 0.4};
  env->step(actions, active, rngs, obs, rewards, terminals);
  const auto tr = direct.step(&actions[1], direct_rng, direct_obs);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(obs[4 + i], direct_obs[i]);
  EXPECT_EQ(rewards[1], tr.reward);
  component.reset();  // before the library unloads
}
