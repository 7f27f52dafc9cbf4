#include "svg_render.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

namespace pois::box2d_plugin {

namespace {

class Canvas {
 public:
  explicit Canvas(const SvgView& v) : v_(v) {
    os_.precision(2);
    os_ << std::fixed;
  }
  double px(double x) const { return (x - v_.x_min) * v_.pixels_per_metre; }
  double py(double y) const { return (v_.y_max - y) * v_.pixels_per_metre; }
  double len(double d) const { return d * v_.pixels_per_metre; }
  std::ostringstream& out() { return os_; }

 private:
  const SvgView& v_;
  std::ostringstream os_;
};

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '<')
      out += "&lt;";
    else if (ch == '>')
      out += "&gt;";
    else if (ch == '&')
      out += "&amp;";
    else
      out += ch;
  }
  return out;
}

const std::uint32_t dynamic_colours[] = {0x4c78a8, 0xf58518, 0x54a24b, 0xe45756, 0x72b7b2, 0xb279a2};
constexpr std::uint32_t static_fill = 0xc8c8c8, outline = 0x333333, joint_fill = 0xffffff,
                        joint_outline = 0x111111;

std::string hex(std::uint32_t rgb) {
  char text[8];
  std::snprintf(text, sizeof text, "#%06x", static_cast<unsigned>(rgb));
  return text;
}

}  // namespace

void draw_world(const b2World& world, double pixels_per_metre, Scene& scene) {
  std::vector<const b2Body*> bodies;
  for (const b2Body* b = world.GetBodyList(); b; b = b->GetNext()) bodies.push_back(b);
  int dynamic_index = 0;
  // Box2D lists bodies newest first.
  for (auto it = bodies.rbegin(); it != bodies.rend(); ++it) {
    const b2Body* body = *it;
    const std::uint32_t fill =
        body->GetType() == b2_staticBody ? static_fill : dynamic_colours[dynamic_index++ % 6];
    const b2Transform& xf = body->GetTransform();
    for (const b2Fixture* f = body->GetFixtureList(); f; f = f->GetNext()) {
      const b2Shape* shape = f->GetShape();
      Shape out;
      out.fill = fill;
      out.stroke = outline;
      const auto add = [&](b2Vec2 local) {
        const b2Vec2 w = b2Mul(xf, local);
        out.points.push_back(w.x);
        out.points.push_back(w.y);
      };
      switch (shape->GetType()) {
        case b2Shape::e_polygon: {
          const auto* p = static_cast<const b2PolygonShape*>(shape);
          out.kind = Shape::polygon;
          for (int i = 0; i < p->m_count; ++i) add(p->m_vertices[i]);
          break;
        }
        case b2Shape::e_circle: {
          const auto* c = static_cast<const b2CircleShape*>(shape);
          out.kind = Shape::circle;
          out.radius = c->m_radius;
          add(c->m_p);
          break;
        }
        case b2Shape::e_edge: {
          const auto* e = static_cast<const b2EdgeShape*>(shape);
          out.kind = Shape::polyline;
          add(e->m_vertex1);
          add(e->m_vertex2);
          break;
        }
        case b2Shape::e_chain: {
          const auto* ch = static_cast<const b2ChainShape*>(shape);
          out.kind = Shape::polyline;
          for (int i = 0; i < ch->m_count; ++i) add(ch->m_vertices[i]);
          break;
        }
        default:
          continue;
      }
      scene.shapes.push_back(std::move(out));
    }
  }
  for (const b2Joint* j = world.GetJointList(); j; j = j->GetNext()) {
    if (j->GetType() != e_revoluteJoint) continue;
    const b2Vec2 a = j->GetAnchorA();
    scene.circle(a.x, a.y, 4.0 / pixels_per_metre, joint_fill).stroke = joint_outline;
  }
}

void draw_view(const SvgView& v, Scene& scene) {
  scene.window(v.x_min, v.x_max, v.y_min, v.y_max);
  constexpr std::uint32_t red = 0xc0392b;
  const double cross = 6.0 / v.pixels_per_metre;
  for (const SvgMark& m : v.marks) {
    if (m.kind == SvgMark::vertical_line) {
      scene.hairline({m.x, v.y_min, m.x, v.y_max}, red, true);
      scene.label(m.x + 3.0 / v.pixels_per_metre, v.y_max - 38.0 / v.pixels_per_metre, m.label, red);
    } else if (m.kind == SvgMark::horizontal_line) {
      scene.hairline({v.x_min, m.y, v.x_max, m.y}, red, true);
      scene.label(v.x_max - 150.0 / v.pixels_per_metre, m.y + 4.0 / v.pixels_per_metre, m.label, red);
    } else {
      scene.hairline({m.x - cross, m.y - cross, m.x + cross, m.y + cross}, red);
      scene.hairline({m.x - cross, m.y + cross, m.x + cross, m.y - cross}, red);
      scene.label(m.x + 8.0 / v.pixels_per_metre, m.y + 8.0 / v.pixels_per_metre, m.label, red);
    }
  }
}

std::string render_svg(const b2World& world, const SvgView& v) {
  Canvas c(v);
  auto& os = c.out();
  const double width = c.len(v.x_max - v.x_min), height = c.len(v.y_max - v.y_min);
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
     << "\" viewBox=\"0 0 " << width << ' ' << height << "\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";

  // 1 m grid, world axes darker, metre labels along the bottom.
  os << "<g stroke=\"#e6e6e6\" stroke-width=\"1\">\n";
  for (double x = std::ceil(v.x_min); x <= v.x_max; x += 1.0)
    os << "<line x1=\"" << c.px(x) << "\" y1=\"0\" x2=\"" << c.px(x) << "\" y2=\"" << height << "\"/>\n";
  for (double y = std::ceil(v.y_min); y <= v.y_max; y += 1.0)
    os << "<line x1=\"0\" y1=\"" << c.py(y) << "\" x2=\"" << width << "\" y2=\"" << c.py(y) << "\"/>\n";
  os << "</g>\n<g stroke=\"#b0b0b0\" stroke-width=\"1\">\n";
  os << "<line x1=\"" << c.px(0) << "\" y1=\"0\" x2=\"" << c.px(0) << "\" y2=\"" << height << "\"/>\n";
  os << "<line x1=\"0\" y1=\"" << c.py(0) << "\" x2=\"" << width << "\" y2=\"" << c.py(0) << "\"/>\n";
  os << "</g>\n<g font-family=\"sans-serif\" font-size=\"12\" fill=\"#888\">\n";
  for (double x = std::ceil(v.x_min); x <= v.x_max; x += 1.0)
    os << "<text x=\"" << c.px(x) + 2 << "\" y=\"" << height - 4 << "\">" << static_cast<int>(x)
       << " m</text>\n";
  os << "</g>\n";

  Scene scene;
  draw_world(world, v.pixels_per_metre, scene);
  for (const Shape& s : scene.shapes) {
    const auto& p = s.points;
    if (s.kind == Shape::circle) {
      const bool joint = s.fill == joint_fill;
      os << "<circle cx=\"" << c.px(p[0]) << "\" cy=\"" << c.py(p[1]) << "\" r=\"" << c.len(s.radius)
         << "\" fill=\"" << hex(s.fill) << (joint ? "" : "\" fill-opacity=\"0.9") << "\" stroke=\""
         << hex(s.stroke) << "\" stroke-width=\"1.5\"/>\n";
      continue;
    }
    os << (s.kind == Shape::polygon
               ? "<polygon fill=\"" + hex(s.fill) + "\" fill-opacity=\"0.9\" stroke-width=\"1.5\""
               : std::string("<polyline fill=\"none\" stroke-width=\"3\""))
       << " stroke=\"" << hex(s.stroke) << "\" points=\"";
    for (std::size_t i = 0; i + 1 < p.size(); i += 2) os << c.px(p[i]) << ',' << c.py(p[i + 1]) << ' ';
    os << "\"/>\n";
  }
  os << "<g stroke=\"#c0392b\" stroke-width=\"1.5\" fill=\"none\" font-family=\"sans-serif\" "
        "font-size=\"12\">\n";
  for (const SvgMark& m : v.marks) {
    if (m.kind == SvgMark::vertical_line) {
      os << "<line x1=\"" << c.px(m.x) << "\" y1=\"0\" x2=\"" << c.px(m.x) << "\" y2=\"" << height
         << "\" stroke-dasharray=\"6 4\"/>\n";
      os << "<text x=\"" << c.px(m.x) + 3 << "\" y=\"38\" fill=\"#c0392b\" stroke=\"none\">"
         << xml_escaped(m.label) << "</text>\n";
    } else if (m.kind == SvgMark::horizontal_line) {
      os << "<line x1=\"0\" y1=\"" << c.py(m.y) << "\" x2=\"" << width << "\" y2=\"" << c.py(m.y)
         << "\" stroke-dasharray=\"6 4\"/>\n";
      os << "<text x=\"" << width - 150 << "\" y=\"" << c.py(m.y) - 4
         << "\" fill=\"#c0392b\" stroke=\"none\">" << xml_escaped(m.label) << "</text>\n";
    } else {
      const double x = c.px(m.x), y = c.py(m.y);
      os << "<line x1=\"" << x - 6 << "\" y1=\"" << y - 6 << "\" x2=\"" << x + 6 << "\" y2=\"" << y + 6
         << "\"/>\n";
      os << "<line x1=\"" << x - 6 << "\" y1=\"" << y + 6 << "\" x2=\"" << x + 6 << "\" y2=\"" << y - 6
         << "\"/>\n";
      os << "<text x=\"" << x + 8 << "\" y=\"" << y - 8 << "\" fill=\"#c0392b\" stroke=\"none\">"
         << xml_escaped(m.label) << "</text>\n";
    }
  }
  os << "</g>\n";
  if (!v.title.empty())
    os << "<text x=\"8\" y=\"20\" font-family=\"sans-serif\" font-size=\"15\" fill=\"#222\">"
       << xml_escaped(v.title) << "</text>\n";
  os << "</svg>\n";
  return os.str();
}

}  // namespace pois::box2d_plugin
