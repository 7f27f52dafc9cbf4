// pois-box2d-render <output-dir> [task...]: writes <task>.svg, the task's Box2D world in
// its nominal initial state (the centre of its initial-state distribution), for the docs.
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <string>
#include <utility>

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

// The task's own view (the render hook's window and marks) with a title.
SvgView titled(SvgView view, std::string title) {
  view.title = std::move(title);
  return view;
}

std::map<std::string, std::function<std::string()>> renderers() {
  return {
      {"cartpole",
       [] {
         double obs[16];
         auto t = make_task<CartPole>();
         t.set_state(CartPoleState{}, obs);
         return render_svg(t.model().world(), titled(CartPole::view(), "cartpole: upright at rest"));
       }},
      {"inverted-pendulum",
       [] {
         double obs[16];
         auto t = make_task<InvertedPendulum>();
         t.set_state(CartPoleState{0.0, 0.0, std::numbers::pi, 0.0}, obs);
         return render_svg(t.model().world(),
                           titled(InvertedPendulum::view(), "inverted-pendulum: hanging at rest"));
       }},
      {"mountain-car",
       [] {
         double obs[16];
         auto t = make_task<MountainCar>();
         t.set_state(MountainCarState{}, obs);
         return render_svg(t.world(), titled(MountainCar::view(), "mountain-car: car at (0, 0.05)"));
       }},
      {"acrobot",
       [] {
         double obs[16];
         auto t = make_task<Acrobot>();
         t.set_state(AcrobotState{}, obs);
         return render_svg(t.world(), titled(Acrobot::view(), "acrobot: hanging at rest"));
       }},
      {"double-inverted-pendulum",
       [] {
         double obs[16];
         auto t = make_task<DoubleInvertedPendulum>();
         t.set_state(DoublePendulumState{}, obs);
         return render_svg(t.world(),
                           titled(DoubleInvertedPendulum::view(), "double-inverted-pendulum: upright"));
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
