#include "child_runs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "checkpoint/atomic_file.hpp"
#include "core/errors.hpp"
#include "core/regular_file.hpp"
#include "csv_table.hpp"
#include "manifest/document.hpp"
#include "statistics.hpp"

namespace pois::app {

namespace fs = std::filesystem;

RunLock lock_output_directory(const std::string& out, const std::string& command) {
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw InputError({"--out", 0, 0}, out + " exists and is not a directory");
  fs::create_directories(out, ec);
  if (ec) throw InputError({"--out", 0, 0}, "cannot create " + out + ": " + ec.message());
  return RunLock::acquire(out, command);
}

void check_seed_range(std::uint64_t base, std::int64_t seeds) {
  if (seeds < 1) throw InputError({"--seeds", 0, 0}, "must be at least 1");
  constexpr auto most = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (base > most || static_cast<std::uint64_t>(seeds) - 1 > most - base)
    throw InputError({"--seeds", 0, 0}, std::to_string(seeds) + " seeds from run.seed " +
                                            std::to_string(base) + " go past the largest seed, " +
                                            std::to_string(most) +
                                            " (run.seed + seeds - 1 must be at most that)");
}

bool overrides_set(const std::vector<std::string>& overrides, const std::string& key) {
  for (const auto& s : overrides)
    if (ManifestDocument::override_path(s) == key) return true;
  return false;
}

void refuse_output_override(const std::vector<std::string>& overrides) {
  for (const auto& s : overrides)
    if (ManifestDocument::override_path(s) == "run.output")
      throw InputError({"--set " + s, 0, 0},
                       "run.output is the sweep's to set: seed s runs in OUT/seed-<s> (--out)");
}

fs::path seed_directory(const fs::path& dir, std::uint64_t seed) {
  return dir / ("seed-" + std::to_string(seed));
}

std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string csv_text(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

bool is_complete(const fs::path& run, std::size_t iterations) {
  try {
    // Not complete unless a regular file says so: a FIFO would block; the run refuses it.
    if (read_regular_file(run / "summary.json", Links::follow).find("\"status\": \"complete\"") ==
        std::string::npos)
      return false;
    return CsvTable::read(run / "progress.csv").rows.size() >= iterations;
  } catch (const InputError&) {
    return false;
  }
}

void write_aggregate(const fs::path& file, const std::vector<fs::path>& runs, std::size_t most_rows) {
  std::size_t rows = most_rows;
  std::vector<double> sum, episodes, timesteps, squares;
  auto each_run = [&](const auto& visit) {
    for (const auto& run : runs) {
      const fs::path path = run / "progress.csv";
      const CsvTable t = CsvTable::read(path);
      rows = std::min(rows, t.rows.size());
      const std::size_t r = t.column("return_mean", path.string());
      const std::size_t e = t.column("episodes", path.string());
      const std::size_t s = t.column("timesteps", path.string());
      for (std::size_t i = 0; i < rows; ++i) visit(i, t.rows[i][r], t.rows[i][e], t.rows[i][s]);
    }
  };
  sum.resize(std::min(most_rows, CsvTable::read(runs.front() / "progress.csv").rows.size()));
  episodes = timesteps = squares = sum;
  each_run([&](std::size_t i, double ret, double eps, double steps) {
    sum[i] += ret;
    episodes[i] += eps;
    timesteps[i] += steps;
  });
  const double k = static_cast<double>(runs.size());
  each_run([&](std::size_t i, double ret, double, double) {
    const double d = ret - sum[i] / k;
    squares[i] += d * d;
  });
  std::ostringstream os;
  os << "iteration,seeds,episodes,timesteps,return_mean,return_sd,return_ci_low,return_ci_high\n";
  for (std::size_t i = 0; i < rows; ++i) {
    const MeanInterval m = mean_interval(runs.size(), sum[i] / k, squares[i]);
    os << i + 1 << "," << runs.size() << "," << csv_number(episodes[i] / k) << ","
       << csv_number(timesteps[i] / k) << "," << csv_number(m.mean) << "," << csv_number(m.sd) << ","
       << csv_number(m.mean - m.half_width) << "," << csv_number(m.mean + m.half_width) << "\n";
  }
  // Whole or not at all: a reader never sees half an aggregate.
  write_file_atomically(file, os.str());
}

}  // namespace pois::app
