#include "episode_animation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <utility>

namespace pois::app {

namespace {

constexpr double max_width = 720.0, max_height = 480.0, min_width = 720.0, margin = 12.0, header = 44.0;

std::string colour(std::uint32_t rgb) {
  char text[8];
  std::snprintf(text, sizeof text, "#%06x", static_cast<unsigned>(rgb & 0xffffffu));
  return text;
}

std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else if (static_cast<unsigned char>(c) >= 0x20 || c == '\t')
      out += c;
  }
  return out;
}

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", std::isfinite(v) ? v : 0.0);
  return text;
}

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9gs", s);
  return text;
}

// 1, 2 or 5 times a power of ten, near span / 8.
double grid_step(double span) {
  const double raw = span / 8.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

// Which recorded steps become frames: all, or every k-th and the last.
std::vector<std::size_t> frame_steps(std::size_t recorded) {
  const std::size_t stride = (recorded + max_animation_frames - 1) / max_animation_frames;
  std::vector<std::size_t> steps;
  for (std::size_t s = 0; s < recorded; s += std::max<std::size_t>(stride, 1)) steps.push_back(s);
  if (steps.empty() || steps.back() != recorded - 1) steps.push_back(recorded - 1);
  while (steps.size() > max_animation_frames) steps.erase(steps.end() - 2);
  return steps;
}

// World window -> pixels.
struct View {
  double x0 = -1, x1 = 1, y0 = -1, y1 = 1, scale = 1, width = 0, height = 0;
  double px(double x) const { return margin + (x - x0) * scale; }
  double py(double y) const { return header + (y1 - y) * scale; }
};

View fit(const std::vector<Scene>& scenes) {
  View v;
  v.x0 = v.y0 = 1e300;
  v.x1 = v.y1 = -1e300;
  for (const Scene& s : scenes) {
    if (!(std::isfinite(s.x_min) && std::isfinite(s.x_max) && std::isfinite(s.y_min) &&
          std::isfinite(s.y_max)))
      continue;
    v.x0 = std::min(v.x0, s.x_min), v.x1 = std::max(v.x1, s.x_max);
    v.y0 = std::min(v.y0, s.y_min), v.y1 = std::max(v.y1, s.y_max);
  }
  if (!(v.x1 > v.x0)) v.x0 = -1, v.x1 = 1;
  if (!(v.y1 > v.y0)) v.y0 = -1, v.y1 = 1;
  v.scale = std::min(max_width / (v.x1 - v.x0), max_height / (v.y1 - v.y0));
  // Wide enough for the title and the frame's line: a narrow window grows on both sides.
  const double narrow = (min_width - 2 * margin) / v.scale - (v.x1 - v.x0);
  if (narrow > 0) v.x0 -= narrow / 2, v.x1 += narrow / 2;
  v.width = (v.x1 - v.x0) * v.scale + 2 * margin;
  v.height = (v.y1 - v.y0) * v.scale + header + margin;
  return v;
}

void points(std::ostringstream& os, const View& v, const std::vector<double>& xy) {
  for (std::size_t i = 0; i + 1 < xy.size(); i += 2)
    os << num(v.px(xy[i])) << ',' << num(v.py(xy[i + 1])) << ' ';
}

void draw_shape(std::ostringstream& os, const View& v, const Shape& s) {
  if (s.points.size() < 2) return;
  switch (s.kind) {
    case Shape::polygon:
      os << "<polygon fill=\"" << colour(s.fill) << "\" fill-opacity=\"0.9\" stroke=\"" << colour(s.stroke)
         << "\" stroke-width=\"1.5\" points=\"";
      points(os, v, s.points);
      os << "\"/>\n";
      break;
    case Shape::circle:
      os << "<circle cx=\"" << num(v.px(s.points[0])) << "\" cy=\"" << num(v.py(s.points[1])) << "\" r=\""
         << num(std::max(s.radius * v.scale, 1.0)) << "\" fill=\"" << colour(s.fill) << "\" stroke=\""
         << colour(s.stroke) << "\" stroke-width=\"1.5\"/>\n";
      break;
    case Shape::polyline:
      if (s.radius > 0) {  // a bar: an outline underneath, then its body
        const double w = 2 * s.radius * v.scale;
        for (int layer = 0; layer < 2; ++layer) {
          os << "<polyline fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\" stroke=\""
             << colour(layer == 0 ? s.stroke : s.fill) << "\" stroke-width=\"" << num(layer == 0 ? w + 3 : w)
             << "\" points=\"";
          points(os, v, s.points);
          os << "\"/>\n";
        }
      } else {
        os << "<polyline fill=\"none\" stroke=\"" << colour(s.stroke) << "\" stroke-width=\"1.5\""
           << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"";
        points(os, v, s.points);
        os << "\"/>\n";
      }
      break;
    case Shape::text:
      os << "<text x=\"" << num(v.px(s.points[0])) << "\" y=\"" << num(v.py(s.points[1]))
         << "\" font-family=\"sans-serif\" font-size=\"12\" fill=\"" << colour(s.fill) << "\">"
         << escaped(s.label) << "</text>\n";
      break;
  }
}

std::string grid(const View& v) {
  std::ostringstream os;
  const double step = grid_step(std::max(v.x1 - v.x0, v.y1 - v.y0));
  os << "<g stroke=\"#e6e6e6\" stroke-width=\"1\">\n";
  for (double x = std::ceil(v.x0 / step) * step; x <= v.x1 + 1e-9; x += step)
    os << "<line x1=\"" << num(v.px(x)) << "\" y1=\"" << num(v.py(v.y1)) << "\" x2=\"" << num(v.px(x))
       << "\" y2=\"" << num(v.py(v.y0)) << "\"/>\n";
  for (double y = std::ceil(v.y0 / step) * step; y <= v.y1 + 1e-9; y += step)
    os << "<line x1=\"" << num(v.px(v.x0)) << "\" y1=\"" << num(v.py(y)) << "\" x2=\"" << num(v.px(v.x1))
       << "\" y2=\"" << num(v.py(y)) << "\"/>\n";
  os << "</g>\n<g font-family=\"sans-serif\" font-size=\"10\" fill=\"#999\">\n";
  for (double x = std::ceil(v.x0 / step) * step; x <= v.x1 + 1e-9; x += step) {
    char label[32];
    std::snprintf(label, sizeof label, "%g", std::abs(x) < 1e-9 ? 0.0 : x);
    os << "<text x=\"" << num(v.px(x) + 2) << "\" y=\"" << num(v.py(v.y0) - 3) << "\">" << label
       << "</text>\n";
  }
  os << "</g>\n";
  return os.str();
}

// An observation plot: one panel per observation (at most 8), a cursor per frame.
struct Plot {
  double width = max_width + 2 * margin, panel = 70, left = 150;
  Eigen::Index shown = 0;
  double height() const { return header + static_cast<double>(shown) * (panel + 8) + 24; }
  double px(std::size_t step, std::size_t steps) const {
    return left + (width - left - margin) *
                      (steps > 1 ? static_cast<double>(step) / static_cast<double>(steps - 1) : 0.0);
  }
};

std::string frame_label(const EpisodeRecording& r, std::size_t step) {
  char text[96];
  if (r.time_step > 0)
    std::snprintf(text, sizeof text, "t = %.2f s (step %zu), return %.6g",
                  static_cast<double>(step) * r.time_step, step, r.returns[step]);
  else
    std::snprintf(text, sizeof text, "step %zu, return %.6g", step, r.returns[step]);
  return text;
}

// An episode's picture: its size, what every frame shares (the grid, or the observation
// panels), and the shapes of one recorded step. The animation, a still and a filmstrip are
// all made of these.
struct Picture {
  double width = 0, height = 0;
  std::string background;
  std::function<std::string(std::size_t)> frame;  // the shapes of recorded step s
};

Picture picture(const EpisodeRecording& r) {
  Picture out;
  if (!r.scenes.empty()) {
    const View v = fit(r.scenes);
    out.width = v.width, out.height = v.height;
    out.background = grid(v);
    out.frame = [&r, v](std::size_t s) {
      std::ostringstream f;
      for (const Shape& shape : r.scenes[s].shapes) draw_shape(f, v, shape);
      return f.str();
    };
    return out;
  }
  Plot p;
  p.shown = std::min<Eigen::Index>(r.observations.rows(), 8);
  out.width = p.width, out.height = p.height();
  const auto n = static_cast<std::size_t>(r.observations.cols());
  // Panel i's range [lo, hi] (an empty or non-finite one widened) and its pixel rows.
  std::vector<std::pair<double, double>> range;
  for (Eigen::Index i = 0; i < p.shown; ++i) {
    double lo = n ? r.observations.row(i).minCoeff() : -1.0, hi = n ? r.observations.row(i).maxCoeff() : 1.0;
    if (!std::isfinite(lo) || !std::isfinite(hi)) lo = -1, hi = 1;
    if (!(hi > lo)) lo -= 1, hi += 1;
    range.emplace_back(lo, hi);
  }
  const auto py = [p, range](Eigen::Index i, double y) {
    const auto [lo, hi] = range[static_cast<std::size_t>(i)];
    const double top = header + static_cast<double>(i) * (p.panel + 8);
    return top + p.panel * (hi - std::clamp(std::isfinite(y) ? y : lo, lo, hi)) / (hi - lo);
  };
  std::ostringstream background;
  for (Eigen::Index i = 0; i < p.shown; ++i) {
    const double top = header + static_cast<double>(i) * (p.panel + 8);
    const auto [lo, hi] = range[static_cast<std::size_t>(i)];
    background << "<rect x=\"" << num(p.left) << "\" y=\"" << num(top) << "\" width=\""
               << num(p.width - p.left - margin) << "\" height=\"" << num(p.panel)
               << "\" fill=\"#fafafa\" stroke=\"#ddd\"/>\n";
    char label[96];
    std::snprintf(label, sizeof label, "observation %ld", static_cast<long>(i));
    background << "<text x=\"8\" y=\"" << num(top + 16)
               << "\" font-family=\"sans-serif\" font-size=\"12\" fill=\"#222\">" << label << "</text>\n";
    std::snprintf(label, sizeof label, "[%.3g, %.3g]", lo, hi);
    background << "<text x=\"8\" y=\"" << num(top + 32)
               << "\" font-family=\"sans-serif\" font-size=\"10\" fill=\"#888\">" << label << "</text>\n";
    background << "<polyline fill=\"none\" stroke=\"#4c78a8\" stroke-width=\"1.5\" points=\"";
    for (std::size_t s = 0; s < n; ++s)
      background << num(p.px(s, n)) << ',' << num(py(i, r.observations(i, static_cast<Eigen::Index>(s))))
                 << ' ';
    background << "\"/>\n";
  }
  if (r.observations.rows() > p.shown)
    background << "<text x=\"8\" y=\"" << num(out.height - 6)
               << "\" font-family=\"sans-serif\" font-size=\"11\" fill=\"#888\">the first 8 of "
               << r.observations.rows() << " observations</text>\n";
  out.background = background.str();
  out.frame = [&r, p, py, n, height = out.height](std::size_t s) {
    std::ostringstream f;
    const double x = p.px(s, n);
    f << "<line x1=\"" << num(x) << "\" y1=\"" << num(header - 4) << "\" x2=\"" << num(x) << "\" y2=\""
      << num(height - 20) << "\" stroke=\"#e45756\" stroke-width=\"1.5\"/>\n";
    for (Eigen::Index i = 0; i < p.shown && s < n; ++i)
      f << "<circle cx=\"" << num(x) << "\" cy=\""
        << num(py(i, r.observations(i, static_cast<Eigen::Index>(s)))) << "\" r=\"3\" fill=\"#e45756\"/>\n";
    return f.str();
  };
  return out;
}

std::string svg_open(double width, double height) {
  std::ostringstream os;
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\"" << num(height)
     << "\" viewBox=\"0 0 " << num(width) << ' ' << num(height) << "\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  return os.str();
}

std::string title_text(const EpisodeRecording& r) {
  return "<text x=\"8\" y=\"18\" font-family=\"sans-serif\" font-size=\"14\" fill=\"#222\">" +
         escaped(r.title) + "</text>\n";
}

// Recorded step s's shapes and its line (time, return); `animation` (may be empty) makes it
// part of the animation.
std::string frame_group(const EpisodeRecording& r, const Picture& pic, std::size_t s, bool visible,
                        const std::string& animation) {
  std::ostringstream os;
  os << "<g class=\"frame\" data-step=\"" << s << "\" visibility=\"" << (visible ? "visible" : "hidden")
     << "\">\n"
     << pic.frame(s);
  os << "<text x=\"8\" y=\"36\" font-family=\"sans-serif\" font-size=\"12\" fill=\"#555\">"
     << escaped(r.returns.empty() ? std::string() : frame_label(r, s)) << "</text>\n";
  os << animation << "</g>\n";
  return os.str();
}

}  // namespace

std::string animated_svg(const EpisodeRecording& r) {
  const std::size_t recorded = r.returns.size();
  const std::vector<std::size_t> steps = frame_steps(std::max<std::size_t>(recorded, 1));
  const double seconds_per_step = r.time_step > 0 ? r.time_step : 1.0 / 30.0;
  const double play = static_cast<double>(std::max<std::size_t>(recorded, 1)) * seconds_per_step;
  const double duration = play + animation_pause_s;
  const Picture pic = picture(r);

  std::ostringstream os;
  os << svg_open(pic.width, pic.height) << pic.background << title_text(r);
  // Progress bar along the top: full at the end of the episode, then held for the pause.
  char key[32];
  std::snprintf(key, sizeof key, "%.6f", play / duration);
  os << "<rect x=\"0\" y=\"0\" height=\"3\" width=\"0\" fill=\"#4c78a8\"><animate attributeName=\"width\" "
        "values=\"0;"
     << num(pic.width) << ';' << num(pic.width) << "\" keyTimes=\"0;" << key << ";1\" dur=\""
     << seconds(duration) << "\" repeatCount=\"indefinite\"/></rect>\n";
  for (std::size_t j = 0; j < steps.size(); ++j) {
    const std::size_t s = steps[j];
    std::ostringstream animation;
    if (steps.size() > 1) {
      // Discrete: the value of the last keyTime passed. Frame j is visible from its start
      // to the next frame's start (the last frame to the end of the loop).
      char t0[32], t1[32];
      std::snprintf(t0, sizeof t0, "%.6f", static_cast<double>(s) * seconds_per_step / duration);
      std::snprintf(
          t1, sizeof t1, "%.6f",
          j + 1 < steps.size() ? static_cast<double>(steps[j + 1]) * seconds_per_step / duration : 1.0);
      animation << "<animate attributeName=\"visibility\" calcMode=\"discrete\" dur=\"" << seconds(duration)
                << "\" repeatCount=\"indefinite\" ";
      if (j == 0)
        animation << "values=\"visible;hidden\" keyTimes=\"0;" << t1 << "\"";
      else if (j + 1 == steps.size())
        animation << "values=\"hidden;visible\" keyTimes=\"0;" << t0 << "\"";
      else
        animation << "values=\"hidden;visible;hidden\" keyTimes=\"0;" << t0 << ';' << t1 << "\"";
      animation << "/>\n";
    }
    os << frame_group(r, pic, s, j == 0, animation.str());
  }
  os << "</svg>\n";
  return os.str();
}

std::string still_svg(const EpisodeRecording& r, std::size_t step) {
  const Picture pic = picture(r);
  std::ostringstream os;
  os << svg_open(pic.width, pic.height) << pic.background << title_text(r)
     << frame_group(r, pic, step, true, "") << "</svg>\n";
  return os.str();
}

std::vector<std::size_t> filmstrip_steps(std::size_t recorded, std::size_t frames) {
  std::vector<std::size_t> steps;
  if (recorded == 0 || frames == 0) return steps;
  const std::size_t last = recorded - 1;
  for (std::size_t i = 0; i < frames; ++i)
    steps.push_back(frames == 1 ? 0 : (i * last * 2 + (frames - 1)) / (2 * (frames - 1)));  // rounded
  return steps;
}

std::string filmstrip_svg(const EpisodeRecording& r, std::size_t frames) {
  const Picture pic = picture(r);
  const std::vector<std::size_t> steps = filmstrip_steps(r.returns.size(), frames);
  const double gap = 8;
  const double width = static_cast<double>(steps.size()) * (pic.width + gap) - gap;
  std::ostringstream os;
  os << svg_open(width, pic.height);
  for (std::size_t j = 0; j < steps.size(); ++j) {
    // Each panel is the still of its step, moved right; only the first carries the title.
    os << "<g class=\"panel\" transform=\"translate(" << num(static_cast<double>(j) * (pic.width + gap))
       << " 0)\">\n"
       << pic.background << (j == 0 ? title_text(r) : std::string())
       << frame_group(r, pic, steps[j], true, "");
    os << "<rect x=\"0.5\" y=\"0.5\" width=\"" << num(pic.width - 1) << "\" height=\"" << num(pic.height - 1)
       << "\" fill=\"none\" stroke=\"#bbb\"/>\n</g>\n";
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace pois::app
