#include "figure_file.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "checkpoint/atomic_file.hpp"
#include "core/errors.hpp"

extern char** environ;

namespace pois::app {

namespace fs = std::filesystem;

namespace {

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

std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

FigureFormat figure_format(const std::string& file, const std::string& flag, bool png_accepted) {
  const std::string suffix = lowercase(fs::path(file).extension().string());
  if (suffix == ".svg") return FigureFormat::svg;
  if (!png_accepted)
    throw InputError({flag, 0, 0}, file +
                                       ": the figure is written as SVG (and FILE.png beside it where a "
                                       "converter works); name it .svg");
  if (suffix != ".png") throw InputError({flag, 0, 0}, file + ": writes SVG or PNG; name it .svg or .png");
  if (png_converter().empty())
    throw InputError({flag, 0, 0}, file +
                                       ": a PNG needs rsvg-convert (Debian package librsvg2-bin) or "
                                       "ImageMagick, and neither works here; name it .svg for an SVG");
  return FigureFormat::png;
}

std::string png_converter() {
  static const std::string tool =
      [] {
        std::error_code ec;
        const fs::path dir = fs::temp_directory_path(ec) / ("pois-png-check-" + std::to_string(::getpid()));
        fs::create_directories(dir, ec);
        if (ec) return std::string();
        std::ofstream(dir / "check.svg")
            << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"2\" height=\"2\"><rect width=\"2\" "
               "height=\"2\" fill=\"#123456\"/></svg>\n";
        const std::string found = convert_to_png(dir / "check.svg", dir / "check.png");
        fs::remove_all(dir, ec);
        return found;
      }();
  return tool;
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

void write_figure(const fs::path& file, FigureFormat format, const std::string& svg) {
  if (format == FigureFormat::svg) {
    write_file_atomically(file, svg);
    return;
  }
  // Beside the target, so the last step is a rename within one filesystem.
  const fs::path svg_tmp = file.string() + ".tmp.svg", png_tmp = file.string() + ".tmp.png";
  write_file_atomically(svg_tmp, svg);
  const std::string tool = convert_to_png(svg_tmp, png_tmp);
  std::error_code ec;
  fs::remove(svg_tmp, ec);
  if (tool.empty()) throw std::runtime_error("cannot convert the picture to PNG for " + file.string());
  fs::rename(png_tmp, file, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(png_tmp, ec);
    throw std::runtime_error("cannot write " + file.string() + ": " + why);
  }
}

}  // namespace pois::app
