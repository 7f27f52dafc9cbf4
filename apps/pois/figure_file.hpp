// Figure files the app writes (`pois plot -o`, `pois eval --render`): the format a file's
// suffix names, and SVG to PNG through an external converter. One place, so that no command
// writes one format under another's name.
#pragma once

#include <filesystem>
#include <string>

namespace pois::app {

enum class FigureFormat { svg, png };

// The format `file`'s suffix names: .svg, or .png when `png_accepted` (any letter case).
// Anything else is refused with an InputError naming `flag`. A .png also needs a converter
// that works here (png_converter()), else it is refused the same way, before anything runs.
FigureFormat figure_format(const std::string& file, const std::string& flag, bool png_accepted);

// The first SVG-to-PNG converter that works here ("rsvg-convert", then "ImageMagick"), tried
// once per process on a small SVG; "" when none does.
std::string png_converter();

// Writes `svg_path` as PNG with the first converter that works here (rsvg-convert, then
// ImageMagick); returns its name, or "" when none does.
std::string convert_to_png(const std::filesystem::path& svg_path, const std::filesystem::path& png_path);

// Writes the SVG document `svg` to `file` in `format`, atomically (a PNG goes through a
// temporary SVG beside it). Throws std::runtime_error when a write or the conversion fails.
void write_figure(const std::filesystem::path& file, FigureFormat format, const std::string& svg);

}  // namespace pois::app
