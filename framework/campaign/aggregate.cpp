#include "campaign/aggregate.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "campaign/csv_cells.hpp"
#include "campaign/statistics.hpp"
#include "checkpoint/atomic_file.hpp"
#include "run/run_record.hpp"

namespace pois::campaign {

namespace fs = std::filesystem;

void write_aggregate(const fs::path& file, const std::vector<fs::path>& runs, std::size_t most_rows) {
  if (runs.empty()) throw std::logic_error("write_aggregate of no runs");
  std::size_t rows = most_rows;
  std::vector<double> sum, episodes, timesteps, squares;
  auto each_run = [&](const auto& visit) {
    for (const auto& run : runs) {
      std::size_t i = 0;
      const std::size_t n = read_progress_rows(run, [&](const IterationRecord& r) {
        if (i >= rows) return false;
        visit(i++, r);
        return true;
      });
      rows = std::min(rows, n);
    }
  };
  const std::size_t first = read_progress_rows(runs.front());
  sum.resize(std::min(most_rows, first));
  episodes = timesteps = squares = sum;
  each_run([&](std::size_t i, const IterationRecord& r) {
    sum[i] += r.return_mean;
    episodes[i] += static_cast<double>(r.episodes);
    timesteps[i] += static_cast<double>(r.timesteps);
  });
  const double k = static_cast<double>(runs.size());
  each_run([&](std::size_t i, const IterationRecord& r) {
    const double d = r.return_mean - sum[i] / k;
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

std::optional<RowValue> value_at(const fs::path& run, std::size_t iteration) {
  std::optional<RowValue> v;
  read_progress_rows(run, [&](const IterationRecord& r) {
    if (r.iteration != iteration) return true;
    v = RowValue{r.return_mean, static_cast<double>(r.episodes)};
    return false;
  });
  return v;
}

}  // namespace pois::campaign
