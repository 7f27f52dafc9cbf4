#include "campaign/cost.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "campaign/csv_cells.hpp"
#include "core/errors.hpp"
#include "core/regular_file.hpp"

namespace pois::campaign {

namespace fs = std::filesystem;

namespace {

// One cell of cost.csv that must be a number: non-negative and finite (seconds, or an exit
// code), written whole. Throws naming the cell.
double cost_cell(const std::string& cell, const SourceLocation& where, const char* column) {
  char* end = nullptr;
  const double v = cell.empty() ? 0 : std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v) || v < 0)
    throw InputError(where, std::string(column) + " '" + cell + "' is not a non-negative number");
  return v;
}

}  // namespace

Cost read_cost(const fs::path& run) {
  Cost c;
  const fs::path file = run / cost_file;
  std::error_code ec;
  if (!fs::exists(file, ec)) return c;
  std::istringstream in(read_regular_file(file, Links::follow));  // a FIFO would block the study
  std::string line;
  if (!std::getline(in, line) || line != cost_header)
    throw InputError({file.string(), 1, 1},
                     std::string("is not a study cost file (its first line is not '") + cost_header + "')");
  static constexpr const char* columns[] = {"command", "wall_s", "user_s", "system_s", "exit_code"};
  for (std::uint32_t number = 2; std::getline(in, line); ++number) {
    std::vector<double> v;
    std::size_t start = 0;
    for (std::size_t k = 0; k < std::size(columns); ++k) {
      const std::size_t comma = line.find(',', start);
      const bool last = k + 1 == std::size(columns);
      const SourceLocation where{file.string(), number, static_cast<std::uint32_t>(start + 1)};
      if (last ? comma != std::string::npos : comma == std::string::npos)
        throw InputError(where, "has " + std::string(last ? "more" : "fewer") +
                                    " cells than the 5 of 'command,wall_s,user_s,system_s,exit_code'");
      const std::string cell = line.substr(start, last ? std::string::npos : comma - start);
      if (k == 0 && cell != "run" && cell != "resume")
        throw InputError(where, "command '" + cell + "' is neither run nor resume");
      if (k > 0) v.push_back(cost_cell(cell, where, columns[k]));
      start = comma + 1;
    }
    c.wall_s += v[0], c.cpu_s += v[1] + v[2];
  }
  return c;
}

void append_cost(const fs::path& run, const RunEnd& end) {
  const fs::path file = run / cost_file;
  std::error_code ec;
  const bool fresh = !fs::exists(file, ec);
  std::ofstream out(file, std::ios::binary | std::ios::app);
  if (fresh) out << cost_header << "\n";
  auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  out << (end.resumed ? "resume" : "run") << "," << csv_number(end.wall_s) << ","
      << csv_number(seconds(end.usage.ru_utime)) << "," << csv_number(seconds(end.usage.ru_stime)) << ","
      << end.code << "\n";
}

}  // namespace pois::campaign
