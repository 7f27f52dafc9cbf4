// Learning-curve figures as SVG, like the paper's: per series a mean line and a 95%
// confidence band, optional reference values (the paper's final figures) as dashed lines,
// a legend, labelled axes with ticks. Used by `pois plot` and `pois study`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "figure_file.hpp"  // convert_to_png, for the figures' PNG copies

namespace pois::app {

struct Series {
  std::string label;
  std::vector<double> x, y, low, high;
  std::optional<double> reference;  // drawn dashed in the series' colour, labelled
  std::string reference_label;      // e.g. "paper A-POIS"
  // What the band's interval is over, said in the figure's caption: "3 seeds" (a sweep) or
  // "each batch's 100 episodes" (a run); empty: not said.
  std::string band;
};

// A run directory (progress.csv: batch mean with its t interval over the batch's episodes)
// or a sweep directory (aggregate.csv: mean over seeds with its t interval). `x_axis` is
// trajectories, iterations or timesteps. `y_column` other than return_mean plots that
// progress.csv column of a run directory (an algorithm's own included), without a band, at
// the iterations that have a value. Throws InputError naming `input` (or --y).
Series read_series(const std::string& input, const std::string& x_axis,
                   const std::string& y_column = "return_mean");

// The axes' labels, and whether the x axis starts at 0 (learning curves) or at the data.
struct FigureAxes {
  std::string x_label = "trajectories", y_label = "average return";
  bool x_from_zero = true;
};
// The whole SVG document; `subtitle` (may be empty) is a smaller line under the title. A
// caption under the axes says what each band is over (Series::band), one line per kind.
std::string learning_curve_svg(const std::vector<Series>& series, const FigureAxes& axes,
                               const std::string& title, const std::string& subtitle = "");

// A learning curve over `x_axis` (trajectories, iterations, timesteps) of `y_label`
// (pois plot --y): the FigureAxes overload with x from 0.
std::string learning_curve_svg(const std::vector<Series>& series, const std::string& x_axis,
                               const std::string& title, const std::string& subtitle = "",
                               const std::string& y_label = "average return");

}  // namespace pois::app
