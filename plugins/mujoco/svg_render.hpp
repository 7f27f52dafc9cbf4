// Draws a MuJoCo model as SVG from its geoms at the state in mjData (after mj_forward), so
// the pictures in the docs show the very model a task simulates.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "pois/render.hpp"

namespace pois::mujoco_plugin {

// A task feature that is no geom: a horizontal line at a height (side view) or a point.
struct SvgMark {
  enum Kind { horizontal_line, point } kind = horizontal_line;
  double a = 0.0, b = 0.0;  // point: (a, b) in the view's plane; line: height b
  std::string label;
};

struct SvgView {
  enum Plane { side, top } plane = side;  // side: world x right, z up; top: x right, y up
  std::string title;
  std::vector<SvgMark> marks;
  double width_pixels = 720.0;
};

// Geoms far to near in their rgba colours (capsules, cylinders, spheres, ellipsoids as
// spheres of their largest radius, boxes as their projected outline), planes as the
// ground line, hinge joints as rings, sites as dots, on a 0.5 m grid fitted to the model.
std::string render_svg(const mjModel& m, const mjData& d, const SvgView& view);

// The same geoms, joints and sites as shapes in the view plane's world coordinates (the
// render hook, pois/render.hpp), with a window 0.3 m around them and the ground.
void draw_model(const mjModel& m, const mjData& d, SvgView::Plane plane, Scene& scene);

// The plane a task is seen in (specialised by the tasks seen from above).
template <class T>
inline constexpr SvgView::Plane render_plane = SvgView::side;

}  // namespace pois::mujoco_plugin
