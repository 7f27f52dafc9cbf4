#include "csv_table.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/count.hpp"
#include "core/errors.hpp"
#include "core/regular_file.hpp"

namespace pois::app {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

double number(const std::string& cell, const std::filesystem::path& path, std::size_t line) {
  if (cell.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (cell == "inf") return std::numeric_limits<double>::infinity();
  if (cell == "-inf") return -std::numeric_limits<double>::infinity();
  double v = 0;
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (r.ec != std::errc() || r.ptr != cell.data() + cell.size())
    throw pois::InputError({path.string(), static_cast<std::uint32_t>(line), 0},
                           "not a number: \"" + cell + "\"");
  return v;
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& path) {
  // Read only when it is a regular file: a FIFO or device would block plot, sweep and study.
  std::istringstream in(pois::read_regular_file(path, pois::Links::follow));
  CsvTable t;
  std::string line;
  if (!std::getline(in, line)) throw pois::InputError({path.string(), 0, 0}, "empty file");
  t.columns = split(line);
  std::size_t n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != t.columns.size())
      throw pois::InputError({path.string(), static_cast<std::uint32_t>(n), 0},
                             "has " + count(cells.size(), "cell") + "; the header has " +
                                 std::to_string(t.columns.size()) + " (truncated file?)");
    std::vector<double> row;
    row.reserve(cells.size());
    for (const auto& c : cells) row.push_back(number(c, path, n));
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::size_t CsvTable::column(const std::string& name, const std::string& origin) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw pois::InputError({origin, 0, 0}, "has no column \"" + name + "\"");
}

std::vector<double> CsvTable::values(const std::string& name, const std::string& origin) const {
  const std::size_t c = column(name, origin);
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[c]);
  return v;
}

}  // namespace pois::app
