#include "campaign/cost_model.hpp"

#include <algorithm>
#include <memory>
#include <numeric>

#include "campaign/cost.hpp"
#include "run/run_record.hpp"

namespace pois::campaign {

namespace fs = std::filesystem;

namespace {
constexpr double prior_s_per_step = 1e-6;
}

CostModel::CostModel(const Plan& plan)
    : plan_(plan), cpu_(plan.groups.size(), 0.0), rows_(plan.groups.size(), 0.0) {
  for (std::size_t gi = 0; gi < plan.groups.size(); ++gi) {
    const RunGroup& g = plan.groups[gi];
    for (std::uint64_t k = 0; k < g.seeds && k < 100000; ++k) {
      const fs::path dir = plan.directory({gi, g.first_seed + k});
      std::error_code ec;
      if (!fs::exists(dir / cost_file, ec)) continue;
      const Cost c = read_cost(dir);
      add(gi, read_progress_rows(dir), c.cpu_s);
    }
  }
}

void CostModel::add(std::size_t group, std::size_t rows, double cpu_s) {
  spent_ += cpu_s;
  if (rows == 0) return;
  cpu_[group] += cpu_s;
  rows_[group] += static_cast<double>(rows);
  ++measured_runs_;
}

double CostModel::per_iteration(std::size_t group) const {
  if (rows_[group] > 0) return cpu_[group] / rows_[group];
  double cpu = 0, steps = 0;
  for (std::size_t g = 0; g < cpu_.size(); ++g)
    if (rows_[g] > 0) cpu += cpu_[g], steps += rows_[g] * plan_.groups[g].steps_per_iteration;
  const double per_step = steps > 0 ? cpu / steps : prior_s_per_step;
  return per_step * plan_.groups[group].steps_per_iteration;
}

double CostModel::remaining(const PlannedRun& run, std::size_t rows) const {
  const std::size_t budget = plan_.iterations(run);
  return rows >= budget ? 0.0 : per_iteration(run.group) * static_cast<double>(budget - rows);
}

Plan longest_first(const Plan& plan, const CostModel& model) {
  auto order = std::make_shared<std::vector<PlannedRun>>();
  std::vector<double> cost;
  for (std::uint64_t k = 0; k < plan.size; ++k) {
    order->push_back(plan.run(k));
    cost.push_back(model.remaining(order->back(), read_progress_rows(plan.directory(order->back()))));
  }
  std::vector<std::size_t> index(order->size());
  std::iota(index.begin(), index.end(), 0);
  std::stable_sort(index.begin(), index.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  auto sorted = std::make_shared<std::vector<PlannedRun>>();
  for (std::size_t i : index) sorted->push_back((*order)[i]);
  Plan p = plan;
  p.size = sorted->size();
  p.run = [sorted](std::uint64_t k) { return (*sorted)[k]; };
  return p;
}

}  // namespace pois::campaign
