#include "learning_curve_figure.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "campaign/statistics.hpp"
#include "core/errors.hpp"
#include "csv_table.hpp"

extern char** environ;

namespace pois::app {

using campaign::student_t_quantile;

namespace fs = std::filesystem;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double nice_step(double range, int target) {
  const double raw = range / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * magnitude >= raw) return m * magnitude;
  return 10 * magnitude;
}

std::string tick_text(double v, double step) {
  char buf[32];
  if (std::fabs(v) < step * 1e-9) v = 0;
  if (std::fabs(v) >= 1e6 || (step >= 1e5 && v != 0))
    std::snprintf(buf, sizeof buf, "%gM", v / 1e6);
  else if (std::fabs(v) >= 1e4 || (step >= 1e3 && std::fabs(v) >= 1e3))
    std::snprintf(buf, sizeof buf, "%gk", v / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&')
      o += "&amp;";
    else if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

const char* palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

bool run_quietly(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return false;
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

bool is_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::string(magic + 1, 3) == "PNG";
}

}  // namespace

Series read_series(const std::string& input, const std::string& x_axis) {
  const fs::path dir(input);
  const char* x_column = x_axis == "iterations"  ? "iteration"
                         : x_axis == "timesteps" ? "timesteps"
                                                 : "episodes";
  Series s;
  s.label = fs::path(input).lexically_normal().filename().string();
  if (s.label.empty() || s.label == ".")
    s.label = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  std::error_code ec;
  if (fs::exists(dir / "aggregate.csv", ec)) {
    const fs::path p = dir / "aggregate.csv";
    const CsvTable t = CsvTable::read(p);
    s.x = t.values(x_column, p.string());
    s.y = t.values("return_mean", p.string());
    s.low = t.values("return_ci_low", p.string());
    s.high = t.values("return_ci_high", p.string());
    const auto seeds = t.values("seeds", p.string());
    if (!seeds.empty()) s.label += " (" + std::to_string(static_cast<long>(seeds.front())) + " seeds)";
  } else if (fs::exists(dir / "progress.csv", ec)) {
    const fs::path p = dir / "progress.csv";
    const CsvTable t = CsvTable::read(p);
    s.x = t.values(x_column, p.string());
    s.y = t.values("return_mean", p.string());
    const auto sd = t.values("return_std", p.string());
    const auto episodes = t.values("episodes", p.string());
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      const double n = episodes[i] - (i ? episodes[i - 1] : 0.0);
      // return_std divides by N; the interval uses the sample deviation.
      const double half = n > 1 ? student_t_quantile(0.975, n - 1) * sd[i] / std::sqrt(n - 1) : nan;
      s.low.push_back(s.y[i] - half);
      s.high.push_back(s.y[i] + half);
    }
  } else {
    throw InputError({input, 0, 0},
                     "neither a run directory (progress.csv) nor a sweep directory (aggregate.csv)");
  }
  if (s.y.empty()) throw InputError({input, 0, 0}, "has no iterations to plot");
  return s;
}

std::string learning_curve_svg(const std::vector<Series>& series, const std::string& x_axis,
                               const std::string& title, const std::string& subtitle) {
  FigureAxes axes;
  axes.x_label = x_axis == "iterations"  ? "iterations"
                 : x_axis == "timesteps" ? "environment steps"
                                         : "trajectories";
  return learning_curve_svg(series, axes, title, subtitle);
}

std::string learning_curve_svg(const std::vector<Series>& series, const FigureAxes& axes,
                               const std::string& title, const std::string& subtitle) {
  const double width = 860, height = 540;
  const double left = 88, right = 28, top = title.empty() ? 24 : (subtitle.empty() ? 52 : 70), bottom = 66;
  const double pw = width - left - right, ph = height - top - bottom;

  double xmin = 0, xmax = -std::numeric_limits<double>::infinity();
  double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      xmax = std::max(xmax, s.x[i]);
      if (!axes.x_from_zero) xmin = std::min(xmin, s.x[i]);
      for (double v : {s.y[i], s.low[i], s.high[i]})
        if (std::isfinite(v)) {
          ymin = std::min(ymin, v);
          ymax = std::max(ymax, v);
        }
    }
  for (const auto& s : series)
    if (s.reference) {
      ymin = std::min(ymin, *s.reference);
      ymax = std::max(ymax, *s.reference);
    }
  if (!(xmax > xmin)) xmax = xmin + 1;
  if (!std::isfinite(ymin)) ymin = 0, ymax = 1;
  if (!(ymax > ymin)) ymin -= 1, ymax += 1;
  const double xstep = nice_step(xmax - xmin, 6), ystep = nice_step(ymax - ymin, 6);
  xmin = std::floor(xmin / xstep + 1e-9) * xstep;
  xmax = std::ceil(xmax / xstep - 1e-9) * xstep;
  ymin = std::floor(ymin / ystep + 1e-9) * ystep;
  ymax = std::ceil(ymax / ystep - 1e-9) * ystep;
  auto px = [&](double x) { return left + (x - xmin) / (xmax - xmin) * pw; };
  auto py = [&](double y) { return top + (ymax - y) / (ymax - ymin) * ph; };

  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height
    << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!title.empty())
    o << "<text x=\"" << left + pw / 2 << "\" y=\"30\" text-anchor=\"middle\" font-size=\"18\">"
      << escape(title) << "</text>\n";
  if (!title.empty() && !subtitle.empty())
    o << "<text x=\"" << left + pw / 2 << "\" y=\"52\" text-anchor=\"middle\" font-size=\"13\" fill=\"#444\">"
      << escape(subtitle) << "</text>\n";
  // Grid and ticks.
  o << "<g class=\"axes\" font-size=\"13\" fill=\"#333\">\n";
  for (double v = ymin; v <= ymax + ystep * 1e-6; v += ystep) {
    o << "<line x1=\"" << left << "\" x2=\"" << left + pw << "\" y1=\"" << py(v) << "\" y2=\"" << py(v)
      << "\" stroke=\"#e3e3e3\"/>\n"
      << "<text x=\"" << left - 8 << "\" y=\"" << py(v) + 4.5 << "\" text-anchor=\"end\">"
      << tick_text(v, ystep) << "</text>\n";
  }
  for (double v = xmin; v <= xmax + xstep * 1e-6; v += xstep) {
    o << "<line x1=\"" << px(v) << "\" x2=\"" << px(v) << "\" y1=\"" << top << "\" y2=\"" << top + ph
      << "\" stroke=\"#e3e3e3\"/>\n"
      << "<text x=\"" << px(v) << "\" y=\"" << top + ph + 20 << "\" text-anchor=\"middle\">"
      << tick_text(v, xstep) << "</text>\n";
  }
  o << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"#444\"/>\n";
  o << "<text x=\"" << left + pw / 2 << "\" y=\"" << height - 18
    << "\" text-anchor=\"middle\" font-size=\"15\">" << escape(axes.x_label) << "</text>\n"
    << "<text transform=\"translate(24 " << top + ph / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"15\">" << escape(axes.y_label)
    << "</text>\n</g>\n";

  // Bands, then lines on top.
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const char* colour = palette[k % 10];
    o << "<g class=\"series\" data-label=\"" << escape(s.label) << "\">\n";
    std::size_t i = 0;
    while (i < s.y.size()) {
      while (i < s.y.size() && !(std::isfinite(s.low[i]) && std::isfinite(s.high[i]))) ++i;
      std::size_t j = i;
      while (j < s.y.size() && std::isfinite(s.low[j]) && std::isfinite(s.high[j])) ++j;
      if (j > i) {
        o << "<polygon class=\"band\" fill=\"" << colour
          << "\" fill-opacity=\"0.18\" stroke=\"none\" points=\"";
        for (std::size_t m = i; m < j; ++m) o << px(s.x[m]) << "," << py(s.high[m]) << " ";
        for (std::size_t m = j; m-- > i;) o << px(s.x[m]) << "," << py(s.low[m]) << " ";
        o << "\"/>\n";
      }
      i = j;
    }
    o << "<polyline class=\"mean\" fill=\"none\" stroke=\"" << colour
      << "\" stroke-width=\"2.2\" stroke-linejoin=\"round\" points=\"";
    for (std::size_t m = 0; m < s.y.size(); ++m)
      if (std::isfinite(s.y[m])) o << px(s.x[m]) << "," << py(s.y[m]) << " ";
    o << "\"/>\n</g>\n";
  }

  // Reference values: dashed across the plot, labelled at the right end; labels closer
  // than a text line are pushed apart so each stays readable.
  std::vector<std::pair<double, std::size_t>> labels;
  for (std::size_t k = 0; k < series.size(); ++k)
    if (series[k].reference) labels.emplace_back(py(*series[k].reference) - 5, k);
  std::sort(labels.begin(), labels.end());
  for (std::size_t i = 1; i < labels.size(); ++i)
    labels[i].first = std::max(labels[i].first, labels[i - 1].first + 14);
  for (const auto& [label_y, k] : labels) {
    const double y = py(*series[k].reference);
    char value[32];
    std::snprintf(value, sizeof value, "%g", *series[k].reference);
    o << "<g class=\"reference\" data-label=\"" << escape(series[k].label) << "\">\n<line x1=\"" << left
      << "\" x2=\"" << left + pw << "\" y1=\"" << y << "\" y2=\"" << y << "\" stroke=\"" << palette[k % 10]
      << "\" stroke-width=\"1.4\" stroke-dasharray=\"7 5\"/>\n<text x=\"" << left + pw - 6 << "\" y=\""
      << label_y
      << "\" text-anchor=\"end\" font-size=\"12\" paint-order=\"stroke\" stroke=\"white\" stroke-width=\"3\" "
         "fill=\""
      << palette[k % 10] << "\">" << escape(series[k].reference_label) << ": " << value << "</text>\n</g>\n";
  }

  // Legend in the corner the curves cross least.
  const double row = 22,
               lw = 24 + 8.0 * static_cast<double>([&] {
                           std::size_t n = 0;
                           for (const auto& s : series) n = std::max(n, s.label.size());
                           return n;
                         }()) +
                    36,
               lh = row * static_cast<double>(series.size()) + 12;
  double best_x = left + pw - lw - 10, best_y = top + ph - lh - 10;
  std::size_t best = std::numeric_limits<std::size_t>::max();
  for (const double cx : {left + 10, left + pw - lw - 10})
    for (const double cy : {top + 10, top + ph - lh - 10}) {
      std::size_t hits = 0;
      for (const auto& s : series)
        for (std::size_t m = 0; m < s.y.size(); ++m)
          for (double v : {s.y[m], s.low[m], s.high[m]})
            if (std::isfinite(v) && px(s.x[m]) >= cx && px(s.x[m]) <= cx + lw && py(v) >= cy &&
                py(v) <= cy + lh)
              ++hits;
      if (hits < best) best = hits, best_x = cx, best_y = cy;
    }
  o << "<g class=\"legend\" font-size=\"14\">\n<rect x=\"" << best_x << "\" y=\"" << best_y << "\" width=\""
    << lw << "\" height=\"" << lh << "\" fill=\"white\" fill-opacity=\"0.9\" stroke=\"#bbb\"/>\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const double y = best_y + 6 + row * (static_cast<double>(k) + 0.5);
    o << "<rect x=\"" << best_x + 10 << "\" y=\"" << y - 7 << "\" width=\"26\" height=\"14\" fill=\""
      << palette[k % 10] << "\" fill-opacity=\"0.18\"/>\n"
      << "<line x1=\"" << best_x + 10 << "\" x2=\"" << best_x + 36 << "\" y1=\"" << y << "\" y2=\"" << y
      << "\" stroke=\"" << palette[k % 10] << "\" stroke-width=\"2.2\"/>\n"
      << "<text x=\"" << best_x + 44 << "\" y=\"" << y + 5 << "\">" << escape(series[k].label) << "</text>\n";
  }
  o << "</g>\n</svg>\n";
  return o.str();
}

std::string convert_to_png(const fs::path& svg_path, const fs::path& png_path) {
  std::error_code ec;
  fs::remove(png_path, ec);
  if (run_quietly({"rsvg-convert", "-b", "white", "-o", png_path.string(), svg_path.string()}) &&
      is_png(png_path))
    return "rsvg-convert";
  fs::remove(png_path, ec);
  if (run_quietly(
          {"convert", "-background", "white", "-density", "96", svg_path.string(), png_path.string()}) &&
      is_png(png_path))
    return "ImageMagick";
  fs::remove(png_path, ec);
  return "";
}

}  // namespace pois::app
