// progress.csv: a header, then one row per iteration. The column table below is the one
// place where a column gets its name and its IterationRecord field, so the header, the
// row writer and the row reader (resume's checks) cannot drift apart.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "pois/algorithm.hpp"

namespace pois {

struct IterationRecord {
  std::size_t iteration = 0;                                               // 1-based: the i-th batch
  std::size_t iterations = 0;                                              // of the run
  std::size_t episodes = 0;                                                // cumulative
  std::size_t timesteps = 0;                                               // cumulative
  std::size_t batch_timesteps = 0;                                         // this batch
  double return_mean = 0, return_std = 0, return_min = 0, return_max = 0;  // undiscounted, this batch
  double wall_s = 0;      // cumulative since the start of the run
  double sample_s = 0;    // this iteration's sampling
  double optimize_s = 0;  // this iteration's offline phase
  IterationReport report;
};

// A column's field: counts are written as integers, reals as decimals ("" for NaN, "inf").
using ProgressField = std::variant<std::size_t IterationRecord::*, double IterationRecord::*,
                                   int IterationReport::*, double IterationReport::*>;

struct ProgressColumn {
  const char* name;
  ProgressField field;
};

// The columns every run has, in file order.
const std::vector<ProgressColumn>& progress_table();
// Their names, in order.
const std::vector<std::string>& progress_columns();

// An algorithm's own columns (AlgorithmSpec::columns) follow the common ones; their
// values are IterationReport::columns in the same order. `extra` is empty for an
// algorithm that declares none.
using ExtraColumns = std::vector<ReportColumn>;

// The header line, without its line end.
std::string progress_header(const ExtraColumns& extra = {});

// One row, with its line end.
std::string format_progress_row(const IterationRecord& record, const ExtraColumns& extra = {});

// Reads one row (without its line end) as format_progress_row writes it: every column
// present, counts as unsigned integers, reals as decimals, "", "inf" or "-inf". Sets the
// fields of `record` it covers (the extra columns into record.report.columns); on failure
// returns false and says why in `why` ("3 cells where the header has 20", "episodes is
// not a count: \"x\"").
bool parse_progress_row(std::string_view line, IterationRecord& record, std::string& why,
                        const ExtraColumns& extra = {});

// Why `extra` cannot follow the common columns (a name that is not lowercase letters,
// digits and '_', or that repeats a column), or empty.
std::string check_extra_columns(const ExtraColumns& extra);

}  // namespace pois
