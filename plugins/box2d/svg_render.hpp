// Draws a Box2D world as SVG by walking its bodies, fixtures and joints, so the pictures
// in the docs show the very world a task simulates.
#pragma once

#include <box2d/box2d.h>

#include <string>
#include <vector>

#include "pois/render.hpp"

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

// The world as shapes in world coordinates: bodies in creation order (static grey, dynamic
// coloured in turn; polygons, circles, edges and chains), then revolute joints as rings of
// 4 / pixels_per_metre m. What render_svg draws and the tasks' render hook (pois/render.hpp).
void draw_world(const b2World& world, double pixels_per_metre, Scene& scene);
// The view's window and marks (limit and goal lines, target points) into `scene`.
void draw_view(const SvgView& view, Scene& scene);

// A task's render hook: the view's window and marks, then the world; `time_step` is the
// task's seconds per environment step.
inline void draw_task(const b2World& world, const SvgView& view, double time_step, Scene& scene) {
  draw_view(view, scene);
  draw_world(world, view.pixels_per_metre, scene);
  scene.time_step = time_step;
}

// draw_world on a 1 m grid with the world axes, with the view's marks and title.
std::string render_svg(const b2World& world, const SvgView& view);

}  // namespace pois::box2d_plugin
