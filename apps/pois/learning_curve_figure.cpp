#include "learning_curve_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/count.hpp"
#include "core/errors.hpp"
#include "csv_table.hpp"
#include "statistics.hpp"

namespace pois::app {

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

}  // namespace

Series read_series(const std::string& input, const std::string& x_axis, const std::string& y_column) {
  const fs::path dir(input);
  const char* x_column = x_axis == "iterations"  ? "iteration"
                         : x_axis == "timesteps" ? "timesteps"
                                                 : "episodes";
  Series s;
  s.label = fs::path(input).lexically_normal().filename().string();
  if (s.label.empty() || s.label == ".")
    s.label = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  std::error_code ec;
  if (y_column != "return_mean") {
    const fs::path p = dir / "progress.csv";
    if (!fs::exists(p, ec))
      throw InputError(
          {"--y", 0, 0},
          y_column + ": " + input + " is not a run directory (only a run's progress.csv has every column)");
    const CsvTable t = CsvTable::read(p);
    if (std::find(t.columns.begin(), t.columns.end(), y_column) == t.columns.end())
      throw InputError({"--y", 0, 0}, p.string() + " has no column \"" + y_column + "\"");
    const auto x = t.values(x_column, p.string()), y = t.values(y_column, p.string());
    for (std::size_t i = 0; i < y.size(); ++i)
      if (std::isfinite(y[i])) {  // empty cells: not computed (the last, measured batch)
        s.x.push_back(x[i]);
        s.y.push_back(y[i]);
        s.low.push_back(y[i]);
        s.high.push_back(y[i]);
      }
    if (s.y.empty()) throw InputError({input, 0, 0}, "has no finite \"" + y_column + "\" to plot");
    return s;
  }
  if (fs::exists(dir / "aggregate.csv", ec)) {
    const fs::path p = dir / "aggregate.csv";
    const CsvTable t = CsvTable::read(p);
    s.x = t.values(x_column, p.string());
    s.y = t.values("return_mean", p.string());
    s.low = t.values("return_ci_low", p.string());
    s.high = t.values("return_ci_high", p.string());
    const auto seeds = t.values("seeds", p.string());
    if (!seeds.empty()) {
      s.band = count(static_cast<long>(seeds.front()), "seed");
      s.label += " (" + s.band + ")";
    }
  } else if (fs::exists(dir / "progress.csv", ec)) {
    const fs::path p = dir / "progress.csv";
    const CsvTable t = CsvTable::read(p);
    s.x = t.values(x_column, p.string());
    s.y = t.values("return_mean", p.string());
    const auto sd = t.values("return_std", p.string());
    const auto episodes = t.values("episodes", p.string());
    bool same_batches = true;
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      const double n = episodes[i] - (i ? episodes[i - 1] : 0.0);
      same_batches = same_batches && n == episodes[0];
      // return_std divides by N; the interval uses the sample deviation.
      const double half = n > 1 ? student_t_quantile(0.975, n - 1) * sd[i] / std::sqrt(n - 1) : nan;
      s.low.push_back(s.y[i] - half);
      s.high.push_back(s.y[i] + half);
    }
    s.band = same_batches && !episodes.empty()
                 ? "each batch's " + count(static_cast<long>(episodes[0]), "episode")
                 : std::string("each batch's episodes");
  } else {
    throw InputError({input, 0, 0},
                     "neither a run directory (progress.csv) nor a sweep directory (aggregate.csv)");
  }
  if (s.y.empty()) throw InputError({input, 0, 0}, "has no iterations to plot");
  return s;
}

std::string learning_curve_svg(const std::vector<Series>& series, const std::string& x_axis,
                               const std::string& title, const std::string& subtitle,
                               const std::string& y_label) {
  // The caption: per distinct band, the series whose band it is (named when there are several).
  std::vector<std::pair<std::string, std::vector<std::string>>> bands;
  for (const auto& s : series) {
    if (s.band.empty()) continue;
    auto it = std::find_if(bands.begin(), bands.end(), [&](const auto& b) { return b.first == s.band; });
    if (it == bands.end()) it = bands.insert(bands.end(), {s.band, {}});
    it->second.push_back(s.label);
  }
  std::vector<std::string> caption;
  for (const auto& [band, labels] : bands) {
    std::string line = "band";
    if (bands.size() > 1) {
      line += " of ";
      for (std::size_t i = 0; i < labels.size(); ++i) line += (i ? ", " : "") + labels[i];
    }
    caption.push_back(line + ": 95% Student-t interval of the mean over " + band);
  }
  // The caption goes below the axes, which keep their size.
  const double axes_height = 540, caption_line = 17;
  const double caption_height =
      caption.empty() ? 0.0 : 8 + caption_line * static_cast<double>(caption.size());
  const double width = 860, height = axes_height + caption_height;
  const double left = 88, right = 28, top = title.empty() ? 24 : (subtitle.empty() ? 52 : 70),
               bottom = 66 + caption_height;
  const double pw = width - left - right, ph = height - top - bottom;

  double xmin = 0, xmax = -std::numeric_limits<double>::infinity();
  double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i])) continue;  // not drawn
      xmax = std::max(xmax, s.x[i]);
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
  if (x_axis == "iterations") xmin = 0;
  if (!(xmax > xmin)) xmax = xmin + 1;
  if (!std::isfinite(ymin)) ymin = 0, ymax = 1;
  if (!(ymax > ymin)) ymin -= 1, ymax += 1;
  // Differences of values that may span +-1.8e308 overflow; their halves do not. Halving is
  // exact, so ordinary figures are the same to the last digit.
  auto span = [](double low, double high) { return high / 2 - low / 2; };
  auto step_of = [&](double low, double high) {
    const double range = high - low;
    return std::isfinite(range) ? nice_step(range, 6) : 2 * nice_step(span(low, high), 6);
  };
  const double xstep = step_of(xmin, xmax), ystep = step_of(ymin, ymax);
  // Out to whole steps, unless that passes the largest double.
  auto outward = [](double v, double rounded) { return std::isfinite(rounded) ? rounded : v; };
  xmax = outward(xmax, std::ceil(xmax / xstep - 1e-9) * xstep);
  ymin = outward(ymin, std::floor(ymin / ystep + 1e-9) * ystep);
  ymax = outward(ymax, std::ceil(ymax / ystep - 1e-9) * ystep);
  auto px = [&](double x) { return left + (x / 2 - xmin / 2) / span(xmin, xmax) * pw; };
  auto py = [&](double y) { return top + (ymax / 2 - y / 2) / span(ymin, ymax) * ph; };
  // Ticks until past the end, or until a step no longer moves the value (a range far
  // below the values' precision, or at the largest doubles).
  auto next_tick = [](double v, double step) {
    const double n = v + step;
    return n == v || !std::isfinite(n) ? std::numeric_limits<double>::infinity() : n;
  };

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
  for (double v = ymin; v <= ymax + ystep * 1e-6; v = next_tick(v, ystep)) {
    o << "<line x1=\"" << left << "\" x2=\"" << left + pw << "\" y1=\"" << py(v) << "\" y2=\"" << py(v)
      << "\" stroke=\"#e3e3e3\"/>\n"
      << "<text x=\"" << left - 8 << "\" y=\"" << py(v) + 4.5 << "\" text-anchor=\"end\">"
      << tick_text(v, ystep) << "</text>\n";
  }
  for (double v = xmin; v <= xmax + xstep * 1e-6; v = next_tick(v, xstep)) {
    o << "<line x1=\"" << px(v) << "\" x2=\"" << px(v) << "\" y1=\"" << top << "\" y2=\"" << top + ph
      << "\" stroke=\"#e3e3e3\"/>\n"
      << "<text x=\"" << px(v) << "\" y=\"" << top + ph + 20 << "\" text-anchor=\"middle\">"
      << tick_text(v, xstep) << "</text>\n";
  }
  o << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"#444\"/>\n";
  const char* x_label = x_axis == "iterations"  ? "iterations"
                        : x_axis == "timesteps" ? "environment steps"
                                                : "trajectories";
  o << "<text x=\"" << left + pw / 2 << "\" y=\"" << axes_height - 18
    << "\" text-anchor=\"middle\" font-size=\"15\">" << x_label << "</text>\n"
    << "<text transform=\"translate(24 " << top + ph / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"15\">" << y_label << "</text>\n</g>\n";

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
  o << "</g>\n";
  for (std::size_t i = 0; i < caption.size(); ++i)
    o << "<text class=\"caption\" x=\"" << left << "\" y=\""
      << axes_height + caption_line * static_cast<double>(i + 1) << "\" font-size=\"12\" fill=\"#444\">"
      << escape(caption[i]) << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace pois::app
