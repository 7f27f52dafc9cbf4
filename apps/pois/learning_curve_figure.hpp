// Learning-curve figures as SVG, like the paper's: per series a mean line and a 95%
// confidence band, optional reference values (the paper's final figures) as dashed lines,
// a legend, labelled axes with ticks. Used by `pois plot` and `pois study`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pois::app {

struct Series {
  std::string label;
  std::vector<double> x, y, low, high;
  std::optional<double> reference;  // drawn dashed in the series' colour, labelled
  std::string reference_label;      // e.g. "paper A-POIS"
};

// A run directory (progress.csv: batch mean with its t interval over the batch's episodes)
// or a sweep directory (aggregate.csv: mean over seeds with its t interval). `x_axis` is
// trajectories, iterations or timesteps. Throws InputError naming `input`.
Series read_series(const std::string& input, const std::string& x_axis);

// The axes' labels, and whether the x axis starts at 0 (learning curves) or at the data.
struct FigureAxes {
  std::string x_label = "trajectories", y_label = "average return";
  bool x_from_zero = true;
};
std::string learning_curve_svg(const std::vector<Series>& series, const FigureAxes& axes,
                               const std::string& title, const std::string& subtitle = "");

// The whole SVG document; `subtitle` (may be empty) is a smaller line under the title.
std::string learning_curve_svg(const std::vector<Series>& series, const std::string& x_axis,
                               const std::string& title, const std::string& subtitle = "");

// Writes `svg_path` as PNG with the first converter that works here (rsvg-convert, then
// ImageMagick); returns its name, or "" when none does.
std::string convert_to_png(const std::filesystem::path& svg_path, const std::filesystem::path& png_path);

}  // namespace pois::app
