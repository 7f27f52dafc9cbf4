// The optional render hook of tasks: `pois eval RUN --render FILE.svg` draws one
// evaluation episode as an animated SVG. A task that has a member
//
//   void draw(pois::Scene& scene) const;   // (or non-const)
//
// describes its current state as shapes in world coordinates (x right, y up, metres or
// the task's own units) and a window to see them in; TaskEnvironment finds the member and
// Environment::draw forwards to it. The host calls it after reset() and after every step
// of the rendered episode, never while sampling, so it may allocate. Tasks without it are
// shown as a plot of their observations against time.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace pois {

struct Shape {
  enum Kind : std::uint8_t {
    polygon,   // closed, filled, outlined
    circle,    // points = centre; radius
    polyline,  // open; radius = half its width in world units (a capsule), 0: a hairline
    text,      // points = anchor (left end of the baseline); label
  };
  Kind kind = polygon;
  std::vector<double> points;  // x0, y0, x1, y1, ...
  double radius = 0.0;
  std::uint32_t fill = 0x4c78a8;    // 0xRRGGBB: inside, a thick polyline's body, text
  std::uint32_t stroke = 0x333333;  // outline; a hairline's colour
  bool dashed = false;              // hairlines: limits, goals
  std::string label;                // text
};

struct Scene {
  // The window the shapes are meant to be seen in; an animation shows the union of its
  // frames' windows.
  double x_min = -1.0, x_max = 1.0, y_min = -1.0, y_max = 1.0;
  // Simulated seconds per step (0: unknown, the host plays 30 steps per second).
  double time_step = 0.0;
  std::vector<Shape> shapes;  // in drawing order, later ones on top

  void window(double x0, double x1, double y0, double y1) { x_min = x0, x_max = x1, y_min = y0, y_max = y1; }
  Shape& polygon(std::initializer_list<double> xy, std::uint32_t fill) {
    return add(Shape::polygon, xy, 0.0, fill);
  }
  Shape& circle(double x, double y, double radius, std::uint32_t fill) {
    return add(Shape::circle, {x, y}, radius, fill);
  }
  // A bar of half width `radius` with round ends (a link, a capsule).
  Shape& bar(std::initializer_list<double> xy, double radius, std::uint32_t fill) {
    return add(Shape::polyline, xy, radius, fill);
  }
  Shape& hairline(std::initializer_list<double> xy, std::uint32_t colour, bool dashed = false) {
    Shape& s = add(Shape::polyline, xy, 0.0, colour);
    s.stroke = colour;
    s.dashed = dashed;
    return s;
  }
  Shape& label(double x, double y, std::string text, std::uint32_t colour = 0x222222) {
    Shape& s = add(Shape::text, {x, y}, 0.0, colour);
    s.label = std::move(text);
    return s;
  }

 private:
  Shape& add(Shape::Kind kind, std::initializer_list<double> xy, double radius, std::uint32_t fill) {
    Shape s;
    s.kind = kind;
    s.points.assign(xy);
    s.radius = radius;
    s.fill = fill;
    shapes.push_back(std::move(s));
    return shapes.back();
  }
};

}  // namespace pois
