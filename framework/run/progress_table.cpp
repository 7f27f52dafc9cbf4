#include "run/progress_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace pois {

namespace {

using R = IterationRecord;
using P = IterationReport;

std::string csv_real(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

bool read_real(std::string_view cell, double& v) {
  if (cell.empty()) {
    v = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (cell == "inf" || cell == "-inf") {
    v = cell[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return true;
  }
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  // from_chars also reads "nan" and "infinity", which the writer never writes.
  return r.ec == std::errc() && r.ptr == cell.data() + cell.size() && std::isfinite(v);
}

template <typename T>
bool read_count(std::string_view cell, T& v) {
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  return r.ec == std::errc() && r.ptr == cell.data() + cell.size() && v >= 0;
}

}  // namespace

const std::vector<ProgressColumn>& progress_table() {
  static const std::vector<ProgressColumn> table = {
      {"iteration", &R::iteration},
      {"episodes", &R::episodes},
      {"timesteps", &R::timesteps},
      {"return_mean", &R::return_mean},
      {"return_std", &R::return_std},
      {"return_min", &R::return_min},
      {"return_max", &R::return_max},
      {"wall_s", &R::wall_s},
      {"bound", &P::bound},
      {"bound_start", &P::bound_start},
      {"estimate", &P::estimate},
      {"divergence", &P::divergence},
      {"ess", &P::ess},
      {"gradient_norm", &P::gradient_norm},
      {"step_size", &P::step_size},
      {"offline_iterations", &P::offline_iterations},
      {"evaluations", &P::evaluations},
      {"rollbacks", &P::rollbacks},
      {"sample_s", &R::sample_s},
      {"optimize_s", &R::optimize_s},
  };
  return table;
}

const std::vector<std::string>& progress_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& c : progress_table()) v.emplace_back(c.name);
    return v;
  }();
  return names;
}

std::string progress_header(const ExtraColumns& extra) {
  std::string h;
  for (const auto& c : progress_table()) {
    if (!h.empty()) h.push_back(',');
    h.append(c.name);
  }
  for (const auto& c : extra) h.append(",").append(c.name);
  return h;
}

std::string format_progress_row(const IterationRecord& record, const ExtraColumns& extra) {
  std::string row;
  for (const auto& c : progress_table()) {
    if (!row.empty()) row += ',';
    std::visit(
        [&](auto field) {
          using Field = decltype(field);
          if constexpr (std::is_same_v<Field, std::size_t R::*>)
            row += std::to_string(record.*field);
          else if constexpr (std::is_same_v<Field, double R::*>)
            row += csv_real(record.*field);
          else if constexpr (std::is_same_v<Field, int P::*>)
            row += std::to_string(record.report.*field);
          else
            row += csv_real(record.report.*field);
        },
        c.field);
  }
  const auto& values = record.report.columns;
  for (std::size_t k = 0; k < extra.size(); ++k) {
    row += ',';
    const double v = k < values.size() ? values[k] : std::numeric_limits<double>::quiet_NaN();
    if (extra[k].count && std::isfinite(v) && v >= 0 && v == std::floor(v) && v < 9.0e15)
      row += std::to_string(static_cast<long long>(v));
    else
      row += csv_real(v);
  }
  return row + "\n";
}

bool parse_progress_row(std::string_view line, IterationRecord& record, std::string& why,
                        const ExtraColumns& extra) {
  const auto& table = progress_table();
  const std::size_t columns = table.size() + extra.size();
  std::size_t start = 0;
  record.report.columns.assign(extra.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < columns; ++i) {
    const std::size_t comma = line.find(',', start);
    const bool last = i + 1 == columns;
    if ((comma == std::string_view::npos) != last) {
      std::size_t cells = 1;
      for (char ch : line) cells += ch == ',';
      why = std::to_string(cells) + " cells where the header has " + std::to_string(columns);
      return false;
    }
    const std::string_view cell = line.substr(start, last ? std::string_view::npos : comma - start);
    start = comma + 1;
    if (i >= table.size()) {  // an algorithm's own column: counts and reals alike
      const ReportColumn& c = extra[i - table.size()];
      double& v = record.report.columns[i - table.size()];
      if (!read_real(cell, v) || (c.count && std::isfinite(v) && (v < 0 || v != std::floor(v)))) {
        why = c.name + (c.count ? " is not a count: \"" : " is not a number: \"") + std::string(cell) + "\"";
        return false;
      }
      continue;
    }
    const bool ok = std::visit(
        [&](auto field) {
          using Field = decltype(field);
          if constexpr (std::is_same_v<Field, std::size_t R::*>)
            return read_count(cell, record.*field);
          else if constexpr (std::is_same_v<Field, double R::*>)
            return read_real(cell, record.*field);
          else if constexpr (std::is_same_v<Field, int P::*>)
            return read_count(cell, record.report.*field);
          else
            return read_real(cell, record.report.*field);
        },
        table[i].field);
    if (!ok) {
      const bool count = std::holds_alternative<std::size_t R::*>(table[i].field) ||
                         std::holds_alternative<int P::*>(table[i].field);
      why = table[i].name;
      why.append(count ? " is not a count: \"" : " is not a number: \"");
      why.append(cell).append("\"");
      return false;
    }
  }
  return true;
}

std::string check_extra_columns(const ExtraColumns& extra) {
  std::vector<std::string> seen = progress_columns();
  for (const auto& c : extra) {
    const bool well_formed = !c.name.empty() && std::all_of(c.name.begin(), c.name.end(), [](char ch) {
      return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_';
    });
    if (!well_formed) return "column \"" + c.name + "\" is not lowercase letters, digits and '_'";
    if (std::find(seen.begin(), seen.end(), c.name) != seen.end())
      return "column \"" + c.name + "\" repeats a progress.csv column";
    seen.push_back(c.name);
  }
  return {};
}

}  // namespace pois
