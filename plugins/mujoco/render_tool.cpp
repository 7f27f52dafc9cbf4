// pois-mujoco-render <output-dir> [task...]: writes mujoco-<task>.svg, the task's model
// drawn from its geoms at a reset state (seed 1), for the docs. Also `model <file.xml>`.
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "inverted_double_pendulum.hpp"
#include "locomotion.hpp"
#include "mujoco_environment.hpp"
#include "svg_render.hpp"
#include "swimmer.hpp"

using namespace pois::mujoco_plugin;

namespace {

template <class T>
std::string draw(const SvgView& view) {
  MujocoEnvironment<T> env(pois::Params::defaults(T::schema()), pois::Context{});
  pois::Rng rng(1);
  std::vector<double> obs(env.observation_space().dim());
  env.reset(0, rng, obs.data());
  Lane& lane = env.task(0).lane();
  return render_svg(lane.model(), lane.data(), view);
}

std::map<std::string, std::function<std::string()>> renderers() {
  return {
      {"swimmer",
       [] {
         return draw<Swimmer>({SvgView::top, "swimmer (seen from above): reset state", {}, 720});
       }},
      {"inverted-double-pendulum",
       [] {
         return draw<InvertedDoublePendulum>({SvgView::side,
                                              "inverted-double-pendulum: reset state",
                                              {{SvgMark::point, 0.0, 2.0, "target y = 2"},
                                               {SvgMark::horizontal_line, 0.0, 1.0, "ends: tip y <= 1"}},
                                              560});
       }},
      {"hopper",
       [] {
         return draw<Hopper>({SvgView::side,
                              "hopper: reset state",
                              {{SvgMark::horizontal_line, 0.0, 0.7, "ends: torso z <= 0.7"}},
                              480});
       }},
      {"walker2d",
       [] {
         return draw<Walker2d>({SvgView::side,
                                "walker2d: reset state",
                                {{SvgMark::horizontal_line, 0.0, 0.8, "ends: torso z <= 0.8"}},
                                480});
       }},
      {"half-cheetah",
       [] {
         return draw<HalfCheetah>({SvgView::side, "half-cheetah: reset state", {}, 640});
       }},
      {"ant",
       [] {
         return draw<Ant>({SvgView::top, "ant (seen from above): reset state", {}, 520});
       }},
  };
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: pois-mujoco-render <output-dir> [task...]\n";
    return 2;
  }
  const std::string dir = argv[1];
  const auto all = renderers();
  std::vector<std::string> names;
  for (int i = 2; i < argc; ++i) names.emplace_back(argv[i]);
  if (names.empty())
    for (const auto& [name, _] : all) names.push_back(name);
  for (const auto& name : names) {
    const auto it = all.find(name);
    if (it == all.end()) {
      std::cerr << "unknown task '" << name << "'\n";
      return 2;
    }
    const std::string path = dir + "/mujoco-" + name + ".svg";
    std::ofstream out(path);
    out << it->second();
    if (!out) {
      std::cerr << "cannot write " << path << "\n";
      return 1;
    }
    std::cout << path << "\n";
  }
  return 0;
}
