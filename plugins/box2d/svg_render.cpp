#include "svg_render.hpp"

#include <cmath>
#include <sstream>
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

const char* dynamic_colours[] = {"#4c78a8", "#f58518", "#54a24b", "#e45756", "#72b7b2", "#b279a2"};

}  // namespace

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

  std::vector<const b2Body*> bodies;
  for (const b2Body* b = world.GetBodyList(); b; b = b->GetNext()) bodies.push_back(b);
  int dynamic_index = 0;
  for (auto it = bodies.rbegin(); it != bodies.rend(); ++it) {
    const b2Body* body = *it;
    const bool is_static = body->GetType() == b2_staticBody;
    const char* fill = is_static ? "#c8c8c8" : dynamic_colours[dynamic_index++ % 6];
    const b2Transform& xf = body->GetTransform();
    os << "<g fill=\"" << fill << "\" fill-opacity=\"0.9\" stroke=\"#333\" stroke-width=\"1.5\">\n";
    for (const b2Fixture* f = body->GetFixtureList(); f; f = f->GetNext()) {
      const b2Shape* shape = f->GetShape();
      switch (shape->GetType()) {
        case b2Shape::e_polygon: {
          const auto* p = static_cast<const b2PolygonShape*>(shape);
          os << "<polygon points=\"";
          for (int i = 0; i < p->m_count; ++i) {
            const b2Vec2 w = b2Mul(xf, p->m_vertices[i]);
            os << c.px(w.x) << ',' << c.py(w.y) << ' ';
          }
          os << "\"/>\n";
          break;
        }
        case b2Shape::e_circle: {
          const auto* s = static_cast<const b2CircleShape*>(shape);
          const b2Vec2 w = b2Mul(xf, s->m_p);
          os << "<circle cx=\"" << c.px(w.x) << "\" cy=\"" << c.py(w.y) << "\" r=\"" << c.len(s->m_radius)
             << "\"/>\n";
          break;
        }
        case b2Shape::e_edge: {
          const auto* e = static_cast<const b2EdgeShape*>(shape);
          const b2Vec2 a = b2Mul(xf, e->m_vertex1), b = b2Mul(xf, e->m_vertex2);
          os << "<line x1=\"" << c.px(a.x) << "\" y1=\"" << c.py(a.y) << "\" x2=\"" << c.px(b.x) << "\" y2=\""
             << c.py(b.y) << "\" stroke-width=\"3\"/>\n";
          break;
        }
        case b2Shape::e_chain: {
          const auto* ch = static_cast<const b2ChainShape*>(shape);
          os << "<polyline fill=\"none\" stroke-width=\"3\" points=\"";
          for (int i = 0; i < ch->m_count; ++i) {
            const b2Vec2 w = b2Mul(xf, ch->m_vertices[i]);
            os << c.px(w.x) << ',' << c.py(w.y) << ' ';
          }
          os << "\"/>\n";
          break;
        }
        default:
          break;
      }
    }
    os << "</g>\n";
  }

  os << "<g fill=\"white\" stroke=\"#111\" stroke-width=\"1.5\">\n";
  for (const b2Joint* j = world.GetJointList(); j; j = j->GetNext()) {
    if (j->GetType() != e_revoluteJoint) continue;
    const b2Vec2 a = j->GetAnchorA();
    os << "<circle cx=\"" << c.px(a.x) << "\" cy=\"" << c.py(a.y) << "\" r=\"4\"/>\n";
  }
  os << "</g>\n";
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
