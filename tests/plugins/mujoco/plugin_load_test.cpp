// The built plugin library, loaded the way the host loads it (pois::Registry): its seven
// environments, one model per component instance shared by the lanes, models found beside
// the library, and MuJoCo's own message (with its line) for an MJCF file that does not load.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "pois/environment.hpp"
#include "registry/plugin_library.hpp"
#include "registry/registry.hpp"

namespace {

std::shared_ptr<pois::PluginLibrary> library() {
  static pois::Registry registry;
  static std::shared_ptr<pois::PluginLibrary> lib = registry.load(POIS_MUJOCO_PLUGIN_FILE);
  return lib;
}

std::shared_ptr<pois::Environment> create(const std::string& name, pois::Params params,
                                          std::size_t lanes = 1) {
  const pois::ComponentInfo* info = library()->find(name);
  if (!info) throw std::runtime_error("no component " + name);
  pois::Context ctx;
  ctx.lanes = lanes;
  return std::dynamic_pointer_cast<pois::Environment>(library()->create(*info, params, ctx));
}

pois::Params defaults(const std::string& name) {
  return pois::Params::defaults(library()->find(name)->schema);
}

}  // namespace

TEST(MujocoPlugin, RegistersTheSevenEnvironments) {
  const struct {
    const char* name;
    std::size_t obs, act;
  } tasks[] = {{"swimmer", 13, 2},  {"inverted-double-pendulum", 11, 1},
               {"hopper", 11, 3},   {"half-cheetah", 17, 6},
               {"walker2d", 17, 6}, {"ant", 27, 8}};
  for (const auto& t : tasks) {
    const pois::ComponentInfo* info = library()->find(t.name);
    ASSERT_NE(info, nullptr) << t.name;
    EXPECT_EQ(info->kind, pois::Kind::environment);
    auto env = create(t.name, defaults(t.name), 3);
    ASSERT_NE(env, nullptr) << t.name;
    EXPECT_EQ(env->lanes(), 3u);
    EXPECT_EQ(env->observation_space().dim(), t.obs) << t.name;
    EXPECT_EQ(env->action_space().dim(), t.act) << t.name;
    std::vector<double> obs(3 * t.obs), a(3 * t.act, 0.5), r(3);
    std::vector<std::uint8_t> active(3, 1), term(3, 0);
    std::vector<pois::Rng> rngs(3, pois::Rng(1));
    for (std::size_t k = 0; k < 3; ++k) env->reset(k, rngs[k], obs.data() + k * t.obs);
    env->step(a.data(), active.data(), rngs.data(), obs.data(), r.data(), term.data());
    // Same generator, same action: the three lanes agree.
    for (std::size_t i = 0; i < t.obs; ++i) EXPECT_EQ(obs[i], obs[2 * t.obs + i]) << t.name;
  }
  ASSERT_NE(library()->find("model"), nullptr);
}

TEST(MujocoPlugin, ModelsAreFoundBesideTheLibrary) {
  const std::filesystem::path dir = std::filesystem::path(POIS_MUJOCO_PLUGIN_FILE).parent_path() / "mujoco";
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "swimmer.xml"));
  pois::Params p = defaults("model");
  p.set("model", (dir / "ant.xml").string());
  p.set("exclude_root_xy", true);
  EXPECT_EQ(create("model", p)->observation_space().dim(), 13u + 14u);
}

namespace {

std::string refusal(const std::string& component, const std::string& model) {
  pois::Params p = defaults(component);
  p.set("model", model);
  try {
    create(component, p);
  } catch (const pois::ComponentError& e) {
    const auto named = pois::ParamError::parse(e.message());
    EXPECT_TRUE(named && named->first == "model") << e.what();
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MujocoPlugin, BrokenFileGivesMujocosMessageWithItsLine) {
  const std::filesystem::path bad = std::filesystem::temp_directory_path() / "pois_mujoco_broken.xml";
  {
    std::ofstream out(bad);
    out << "<mujoco>\n  <worldbody>\n    <body>\n      <geom type=\"capsule\" size=\"0.1\" wobble=\"3\"/>\n"
           "    </body>\n  </worldbody>\n</mujoco>\n";
  }
  const std::string msg = refusal("model", bad.string());
  EXPECT_NE(msg.find("wobble"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 4"), std::string::npos) << msg;
  EXPECT_NE(msg.find(bad.string()), std::string::npos) << msg;
  std::filesystem::remove(bad);
}

TEST(MujocoPlugin, MissingFileNamesWhereItLooked) {
  const std::string msg = refusal("swimmer", "no_such_swimmer.xml");
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
  EXPECT_NE(msg.find("mujoco/no_such_swimmer.xml"), std::string::npos) << msg;
}
