// `pois plot`: learning curves as SVG written here, like the paper's figures: per run or
// sweep a mean line and a 95% confidence band, a legend, labelled axes with ticks.
// A sweep (aggregate.csv) shows the mean over seeds with its Student-t band; a single
// run (progress.csv) the batch mean return with the band t_{0.975,N-1} s / sqrt(N) over
// its N episodes. FILE.png is written too when rsvg-convert or ImageMagick works here.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "commands.hpp"
#include "core/count.hpp"
#include "core/errors.hpp"
#include "csv_table.hpp"
#include "learning_curve_figure.hpp"

namespace pois::app {

namespace fs = std::filesystem;

int plot_command(const PlotOptions& o) {
  std::error_code ec;
  if (o.inputs.size() == 1 && fs::exists(fs::path(o.inputs[0]) / "study.toml", ec))
    return plot_study(o.inputs[0], o.out, o.png);
  std::vector<Series> series;
  try {
    if (o.x != "trajectories" && o.x != "iterations" && o.x != "timesteps")
      throw InputError({"--x", 0, 0}, "must be trajectories, iterations or timesteps");
    if (!o.labels.empty() && o.labels.size() != o.inputs.size())
      throw InputError({"--label", 0, 0},
                       "give one label per input (" + std::to_string(o.inputs.size()) + ")");
    const fs::path out(o.out);
    figure_format(o.out, "-o", false);  // SVG only: the PNG is written beside it
    for (std::size_t i = 0; i < o.inputs.size(); ++i) {
      series.push_back(read_series(o.inputs[i], o.x, o.y));
      if (!o.labels.empty()) series.back().label = o.labels[i];
    }
    // Same-named directories (sweeps/a/seed-1, sweeps/b/seed-1) are told apart by their parent.
    if (o.labels.empty()) {
      std::vector<bool> shared(series.size(), false);
      for (std::size_t i = 0; i < series.size(); ++i)
        for (std::size_t j = 0; j < series.size(); ++j)
          shared[i] = shared[i] || (i != j && series[i].label == series[j].label);
      for (std::size_t i = 0; i < series.size(); ++i)
        if (shared[i]) {
          const fs::path p = fs::absolute(o.inputs[i]).lexically_normal();
          const fs::path dir = p.filename().empty() ? p.parent_path() : p;
          series[i].label = dir.parent_path().filename().string() + "/" + series[i].label;
        }
    }
    std::ofstream file(out, std::ios::binary | std::ios::trunc);
    if (!file) throw InputError({"-o", 0, 0}, "cannot write " + o.out);
    file << learning_curve_svg(series, o.x, o.title, "", o.y == "return_mean" ? "average return" : o.y);
    if (!file.flush()) throw std::runtime_error("cannot write " + o.out);
  } catch (...) {
    return report_error(std::current_exception());
  }
  std::printf("figure: %s (%s)\n", o.out.c_str(), count(series.size(), "series", "series").c_str());
  if (o.png) {
    fs::path png = fs::path(o.out).replace_extension(".png");
    const std::string tool = convert_to_png(o.out, png);
    if (tool.empty())
      std::printf("no PNG: neither rsvg-convert nor ImageMagick works here (the SVG is complete)\n");
    else
      std::printf("figure: %s (via %s)\n", png.string().c_str(), tool.c_str());
  }
  return exit_success;
}

}  // namespace pois::app
