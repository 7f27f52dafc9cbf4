// Draws a Box2D world as SVG by walking its bodies, fixtures and joints, so the pictures
// in the docs show the very world a task simulates.
#pragma once

#include <box2d/box2d.h>

#include <string>
#include <vector>

namespace pois::box2d_plugin {

// A task feature that is not a body: a limit or goal line (x = value or y = value) or a
// target point.
struct SvgMark {
  enum Kind { vertical_line, horizontal_line, point } kind = vertical_line;
  double x = 0.0, y = 0.0;
  std::string label;
};

struct SvgView {
  double x_min = -3.0, x_max = 3.0, y_min = -1.0, y_max = 3.0;  // world window, m
  double pixels_per_metre = 100.0;
  std::string title;
  std::vector<SvgMark> marks;
};

// Bodies in creation order (static grey, dynamic coloured), revolute joints as rings,
// a 1 m grid with the world axes.
std::string render_svg(const b2World& world, const SvgView& view);

}  // namespace pois::box2d_plugin
