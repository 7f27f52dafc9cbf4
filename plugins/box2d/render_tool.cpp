// pois-box2d-render <output-dir> [task...]: writes <task>.svg, the task's Box2D world in
// its nominal initial state (the centre of its initial-state distribution), for the docs.
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <string>

#include "acrobot.hpp"
#include "cartpole.hpp"
#include "double_inverted_pendulum.hpp"
#include "inverted_pendulum.hpp"
#include "mountain_car.hpp"
#include "svg_render.hpp"

using namespace pois::box2d_plugin;

namespace {

template <class T>
T make_task() {
  return T(pois::Params::defaults(T::schema()));
}

std::map<std::string, std::function<std::string()>> renderers() {
  return {
      {"cartpole",
       [] {
         double obs[16];
         auto t = make_task<CartPole>();
         t.set_state(CartPoleState{}, obs);
         return render_svg(t.model().world(), {-3.0,
                                               3.0,
                                               -0.5,
                                               2.5,
                                               100.0,
                                               "cartpole: upright at rest",
                                               {{SvgMark::vertical_line, -2.4, 0.0, "x = -2.4"},
                                                {SvgMark::vertical_line, 2.4, 0.0, "x = 2.4"}}});
       }},
      {"inverted-pendulum",
       [] {
         double obs[16];
         auto t = make_task<InvertedPendulum>();
         t.set_state(CartPoleState{0.0, 0.0, std::numbers::pi, 0.0}, obs);
         return render_svg(t.model().world(), {-3.5,
                                               3.5,
                                               -0.5,
                                               2.0,
                                               100.0,
                                               "inverted-pendulum: hanging at rest",
                                               {{SvgMark::vertical_line, -3.0, 0.0, "x = -3"},
                                                {SvgMark::vertical_line, 3.0, 0.0, "x = 3"}}});
       }},
      {"mountain-car",
       [] {
         double obs[16];
         auto t = make_task<MountainCar>();
         t.set_state(MountainCarState{}, obs);
         return render_svg(t.world(), {-2.2,
                                       2.2,
                                       -0.3,
                                       2.3,
                                       120.0,
                                       "mountain-car: car at (0, 0.05)",
                                       {{SvgMark::vertical_line, 0.6, 0.0, "goal x = 0.6"}}});
       }},
      {"acrobot",
       [] {
         double obs[16];
         auto t = make_task<Acrobot>();
         t.set_state(AcrobotState{}, obs);
         return render_svg(t.world(), {-2.5,
                                       2.5,
                                       -2.5,
                                       2.5,
                                       80.0,
                                       "acrobot: hanging at rest",
                                       {{SvgMark::point, 0.0, 2.0, "target (0, 2)"}}});
       }},
      {"double-inverted-pendulum",
       [] {
         double obs[16];
         auto t = make_task<DoubleInvertedPendulum>();
         t.set_state(DoublePendulumState{}, obs);
         return render_svg(t.world(), {-1.5,
                                       1.5,
                                       -0.5,
                                       2.3,
                                       160.0,
                                       "double-inverted-pendulum: upright",
                                       {{SvgMark::point, 0.0, 2.0, "target y = 2"},
                                        {SvgMark::horizontal_line, 0.0, 1.0, "ends: tip y <= 1"}}});
       }},
  };
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: pois-box2d-render <output-dir> [task...]\n";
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
    const std::string path = dir + "/" + name + ".svg";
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
