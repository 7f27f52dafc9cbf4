#include "svg_render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <utility>

namespace pois::mujoco_plugin {

namespace {

struct P2 {
  double u, v;
};

// World point -> view plane (u right, v up) and depth (larger is farther from the viewer).
struct Projection {
  SvgView::Plane plane;
  P2 to2d(const mjtNum* p) const { return plane == SvgView::side ? P2{p[0], p[2]} : P2{p[0], p[1]}; }
  double depth(const mjtNum* p) const { return plane == SvgView::side ? p[1] : -p[2]; }
};

std::string colour(const float* rgba) {
  std::ostringstream os;
  os << "rgb(" << static_cast<int>(std::lround(255 * rgba[0])) << ','
     << static_cast<int>(std::lround(255 * rgba[1])) << ',' << static_cast<int>(std::lround(255 * rgba[2]))
     << ')';
  return os.str();
}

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

std::vector<P2> convex_hull(std::vector<P2> p) {
  std::sort(p.begin(), p.end(), [](P2 a, P2 b) { return a.u < b.u || (a.u == b.u && a.v < b.v); });
  auto cross = [](P2 o, P2 a, P2 b) { return (a.u - o.u) * (b.v - o.v) - (a.v - o.v) * (b.u - o.u); };
  std::vector<P2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k > 0 ? k - 1 : 0);
  return h;
}

std::uint32_t rgb(const float* rgba) {
  const auto c = [](float v) {
    return static_cast<std::uint32_t>(std::lround(255 * std::clamp(v, 0.0f, 1.0f)));
  };
  return c(rgba[0]) << 16 | c(rgba[1]) << 8 | c(rgba[2]);
}

}  // namespace

void draw_model(const mjModel& m, const mjData& d, SvgView::Plane plane, Scene& scene) {
  const Projection proj{plane};
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  bool has_plane = false;
  double ground = 0.0;
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_type[g] == mjGEOM_PLANE) {
      has_plane = true;
      ground = d.geom_xpos[3 * g + 2];
      continue;
    }
    const P2 c = proj.to2d(d.geom_xpos + 3 * g);
    const double r = m.geom_rbound[g];
    u0 = std::min(u0, c.u - r), u1 = std::max(u1, c.u + r), v0 = std::min(v0, c.v - r),
    v1 = std::max(v1, c.v + r);
  }
  if (u0 > u1) u0 = v0 = -1, u1 = v1 = 1;
  const bool side_ground = has_plane && plane == SvgView::side;
  if (side_ground && ground > v0 - 0.6) v0 = std::min(v0, ground);
  scene.window(u0 - 0.3, u1 + 0.3, v0 - 0.3, v1 + 0.3);
  if (side_ground)
    scene.polygon({u0 - 50, ground, u1 + 50, ground, u1 + 50, ground - 50, u0 - 50, ground - 50}, 0xdfe8df)
        .stroke = 0xdfe8df;

  std::vector<int> order;
  for (int g = 0; g < m.ngeom; ++g)
    if (m.geom_type[g] != mjGEOM_PLANE && m.geom_rgba[4 * g + 3] > 0.0f) order.push_back(g);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return proj.depth(d.geom_xpos + 3 * a) > proj.depth(d.geom_xpos + 3 * b);
  });
  for (int g : order) {
    const mjtNum* c = d.geom_xpos + 3 * g;
    const mjtNum* R = d.geom_xmat + 9 * g;
    const mjtNum* s = m.geom_size + 3 * g;
    const std::uint32_t fill = rgb(m.geom_rgba + 4 * g);
    const int type = m.geom_type[g];
    if (type == mjGEOM_CAPSULE || type == mjGEOM_CYLINDER) {
      const mjtNum a[3] = {c[0] + R[2] * s[1], c[1] + R[5] * s[1], c[2] + R[8] * s[1]};
      const mjtNum b[3] = {c[0] - R[2] * s[1], c[1] - R[5] * s[1], c[2] - R[8] * s[1]};
      const P2 pa = proj.to2d(a), pb = proj.to2d(b);
      scene.bar({pa.u, pa.v, pb.u, pb.v}, s[0], fill);
    } else if (type == mjGEOM_SPHERE || type == mjGEOM_ELLIPSOID) {
      const P2 p = proj.to2d(c);
      scene.circle(p.u, p.v, type == mjGEOM_SPHERE ? s[0] : std::max({s[0], s[1], s[2]}), fill);
    } else if (type == mjGEOM_BOX) {
      std::vector<P2> corners;
      for (int i = 0; i < 8; ++i) {
        const double sx = (i & 1 ? 1 : -1) * s[0], sy = (i & 2 ? 1 : -1) * s[1], sz = (i & 4 ? 1 : -1) * s[2];
        const mjtNum w[3] = {c[0] + R[0] * sx + R[1] * sy + R[2] * sz,
                             c[1] + R[3] * sx + R[4] * sy + R[5] * sz,
                             c[2] + R[6] * sx + R[7] * sy + R[8] * sz};
        corners.push_back(proj.to2d(w));
      }
      Shape box;
      box.kind = Shape::polygon;
      box.fill = fill;
      for (const P2& p : convex_hull(corners)) {
        box.points.push_back(p.u);
        box.points.push_back(p.v);
      }
      scene.shapes.push_back(std::move(box));
    }
  }
  for (int j = 0; j < m.njnt; ++j) {
    if (m.jnt_type[j] != mjJNT_HINGE) continue;
    const P2 p = proj.to2d(d.xanchor + 3 * j);
    scene.circle(p.u, p.v, 0.02, 0xffffff).stroke = 0x111111;
  }
  for (int i = 0; i < m.nsite; ++i) {
    const P2 p = proj.to2d(d.site_xpos + 3 * i);
    scene.circle(p.u, p.v, 0.015, 0xc0392b).stroke = 0xc0392b;
  }
}

std::string render_svg(const mjModel& m, const mjData& d, const SvgView& view) {
  const Projection proj{view.plane};
  // Extent of the non-plane geoms (bounding spheres) and sites.
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  bool has_plane = false;
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_type[g] == mjGEOM_PLANE) {
      has_plane = true;
      continue;
    }
    const P2 c = proj.to2d(d.geom_xpos + 3 * g);
    const double r = m.geom_rbound[g];
    u0 = std::min(u0, c.u - r), u1 = std::max(u1, c.u + r), v0 = std::min(v0, c.v - r),
    v1 = std::max(v1, c.v + r);
  }
  for (const SvgMark& mk : view.marks) {
    if (mk.kind == SvgMark::point) u0 = std::min(u0, mk.a), u1 = std::max(u1, mk.a);
    v0 = std::min(v0, mk.b), v1 = std::max(v1, mk.b);
  }
  double ground = 0.0;
  if (has_plane && view.plane == SvgView::side) {
    for (int g = 0; g < m.ngeom; ++g)
      if (m.geom_type[g] == mjGEOM_PLANE) ground = d.geom_xpos[3 * g + 2];
    if (ground > v0 - 0.6) v0 = std::min(v0, ground);
  }
  const double margin = 0.3;
  u0 -= margin, u1 += margin, v0 -= margin, v1 += margin + 0.25;  // room for the title
  const double scale = view.width_pixels / (u1 - u0);
  const double width = view.width_pixels, height = (v1 - v0) * scale;
  auto px = [&](double u) { return (u - u0) * scale; };
  auto py = [&](double v) { return (v1 - v) * scale; };

  std::ostringstream os;
  os.precision(2);
  os << std::fixed;
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
     << "\" viewBox=\"0 0 " << width << ' ' << height
     << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  os << "<g stroke=\"#e6e6e6\" stroke-width=\"1\">\n";
  for (double u = std::ceil(u0 * 2) / 2; u <= u1; u += 0.5)
    os << "<line x1=\"" << px(u) << "\" y1=\"0\" x2=\"" << px(u) << "\" y2=\"" << height << "\"/>\n";
  for (double v = std::ceil(v0 * 2) / 2; v <= v1; v += 0.5)
    os << "<line x1=\"0\" y1=\"" << py(v) << "\" x2=\"" << width << "\" y2=\"" << py(v) << "\"/>\n";
  os << "</g>\n<g font-family=\"sans-serif\" font-size=\"11\" fill=\"#888\">\n";
  for (double u = std::ceil(u0); u <= u1; u += 1.0)
    os << "<text x=\"" << px(u) + 2 << "\" y=\"" << height - 4 << "\">" << static_cast<int>(u)
       << " m</text>\n";
  os << "</g>\n";
  if (has_plane && view.plane == SvgView::side)
    os << "<rect x=\"0\" y=\"" << py(ground) << "\" width=\"" << width << "\" height=\""
       << height - py(ground) << "\" fill=\"#dfe8df\"/>\n";

  std::vector<int> order;
  for (int g = 0; g < m.ngeom; ++g)
    if (m.geom_type[g] != mjGEOM_PLANE && m.geom_rgba[4 * g + 3] > 0.0f) order.push_back(g);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return proj.depth(d.geom_xpos + 3 * a) > proj.depth(d.geom_xpos + 3 * b);
  });
  for (int g : order) {
    const mjtNum* c = d.geom_xpos + 3 * g;
    const mjtNum* R = d.geom_xmat + 9 * g;  // row-major; column k is the geom's axis k
    const mjtNum* s = m.geom_size + 3 * g;
    const std::string fill = colour(m.geom_rgba + 4 * g);
    const int type = m.geom_type[g];
    if (type == mjGEOM_CAPSULE || type == mjGEOM_CYLINDER) {
      const mjtNum a[3] = {c[0] + R[2] * s[1], c[1] + R[5] * s[1], c[2] + R[8] * s[1]};
      const mjtNum b[3] = {c[0] - R[2] * s[1], c[1] - R[5] * s[1], c[2] - R[8] * s[1]};
      const P2 pa = proj.to2d(a), pb = proj.to2d(b);
      const char* cap = type == mjGEOM_CAPSULE ? "round" : "butt";
      os << "<line x1=\"" << px(pa.u) << "\" y1=\"" << py(pa.v) << "\" x2=\"" << px(pb.u) << "\" y2=\""
         << py(pb.v) << "\" stroke=\"#333\" stroke-linecap=\"" << cap << "\" stroke-width=\""
         << 2 * s[0] * scale + 3 << "\"/>\n";
      os << "<line x1=\"" << px(pa.u) << "\" y1=\"" << py(pa.v) << "\" x2=\"" << px(pb.u) << "\" y2=\""
         << py(pb.v) << "\" stroke=\"" << fill << "\" stroke-linecap=\"" << cap << "\" stroke-width=\""
         << 2 * s[0] * scale << "\"/>\n";
    } else if (type == mjGEOM_SPHERE || type == mjGEOM_ELLIPSOID) {
      const double r = type == mjGEOM_SPHERE ? s[0] : std::max({s[0], s[1], s[2]});
      const P2 p = proj.to2d(c);
      os << "<circle cx=\"" << px(p.u) << "\" cy=\"" << py(p.v) << "\" r=\"" << r * scale << "\" fill=\""
         << fill << "\" stroke=\"#333\" stroke-width=\"1.5\"/>\n";
    } else if (type == mjGEOM_BOX) {
      std::vector<P2> corners;
      for (int i = 0; i < 8; ++i) {
        const double sx = (i & 1 ? 1 : -1) * s[0], sy = (i & 2 ? 1 : -1) * s[1], sz = (i & 4 ? 1 : -1) * s[2];
        const mjtNum w[3] = {c[0] + R[0] * sx + R[1] * sy + R[2] * sz,
                             c[1] + R[3] * sx + R[4] * sy + R[5] * sz,
                             c[2] + R[6] * sx + R[7] * sy + R[8] * sz};
        corners.push_back(proj.to2d(w));
      }
      os << "<polygon fill=\"" << fill << "\" stroke=\"#333\" stroke-width=\"1.5\" points=\"";
      for (const P2& p : convex_hull(corners)) os << px(p.u) << ',' << py(p.v) << ' ';
      os << "\"/>\n";
    }
  }
  os << "<g fill=\"white\" stroke=\"#111\" stroke-width=\"1.5\">\n";
  for (int j = 0; j < m.njnt; ++j) {
    if (m.jnt_type[j] != mjJNT_HINGE) continue;
    const P2 p = proj.to2d(d.xanchor + 3 * j);
    os << "<circle cx=\"" << px(p.u) << "\" cy=\"" << py(p.v) << "\" r=\"3.5\"/>\n";
  }
  os << "</g>\n<g fill=\"#c0392b\">\n";
  for (int i = 0; i < m.nsite; ++i) {
    const P2 p = proj.to2d(d.site_xpos + 3 * i);
    os << "<circle cx=\"" << px(p.u) << "\" cy=\"" << py(p.v) << "\" r=\"3\"/>\n";
  }
  os << "</g>\n<g stroke=\"#c0392b\" stroke-width=\"1.5\" fill=\"none\" font-family=\"sans-serif\" "
        "font-size=\"12\">\n";
  for (const SvgMark& mk : view.marks) {
    if (mk.kind == SvgMark::horizontal_line) {
      os << "<line x1=\"0\" y1=\"" << py(mk.b) << "\" x2=\"" << width << "\" y2=\"" << py(mk.b)
         << "\" stroke-dasharray=\"6 4\"/>\n<text x=\"" << width - 160 << "\" y=\"" << py(mk.b) - 4
         << "\" fill=\"#c0392b\" stroke=\"none\">" << xml_escaped(mk.label) << "</text>\n";
    } else {
      const double x = px(mk.a), y = py(mk.b);
      os << "<line x1=\"" << x - 6 << "\" y1=\"" << y - 6 << "\" x2=\"" << x + 6 << "\" y2=\"" << y + 6
         << "\"/>\n<line x1=\"" << x - 6 << "\" y1=\"" << y + 6 << "\" x2=\"" << x + 6 << "\" y2=\"" << y - 6
         << "\"/>\n<text x=\"" << x + 8 << "\" y=\"" << y - 8 << "\" fill=\"#c0392b\" stroke=\"none\">"
         << xml_escaped(mk.label) << "</text>\n";
    }
  }
  os << "</g>\n";
  if (!view.title.empty())
    os << "<text x=\"8\" y=\"20\" font-family=\"sans-serif\" font-size=\"15\" fill=\"#222\">"
       << xml_escaped(view.title) << "</text>\n";
  os << "</svg>\n";
  return os.str();
}

}  // namespace pois::mujoco_plugin
