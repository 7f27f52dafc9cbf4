// Expected CPU time of a campaign's runs, from what its runs have cost so far (cost.csv
// over the rows each made): per group (curve) the CPU seconds per iteration; a group with
// nothing measured yet takes the others' CPU seconds per environment step times its own
// steps per iteration (episodes x horizon). It orders pois-mpi's runs (longest first) and
// gives the progress line its ETA.
#pragma once

#include <cstddef>
#include <vector>

#include "campaign/campaign.hpp"

namespace pois::campaign {

class CostModel {
 public:
  // Reads the cost.csv and progress.csv of every planned run directory that has them.
  explicit CostModel(const Plan& plan);

  // CPU seconds one iteration of the group's runs is expected to take.
  double per_iteration(std::size_t group) const;
  // CPU seconds the run needs from `rows` done to its budget.
  double remaining(const PlannedRun& run, std::size_t rows) const;
  // Whether anything was measured (else the estimates are a prior of 1 microsecond per step).
  bool measured() const { return measured_runs_ > 0; }
  std::size_t measured_runs() const { return measured_runs_; }
  // CPU seconds spent so far by the plan's runs (their cost.csv).
  double spent() const { return spent_; }
  // Adds a finished process's cost (a run that did `rows` more rows for `cpu_s`).
  void add(std::size_t group, std::size_t rows, double cpu_s);

 private:
  const Plan& plan_;
  std::vector<double> cpu_, rows_;  // per group: measured CPU seconds and the rows they made
  double spent_ = 0;
  std::size_t measured_runs_ = 0;
};

// The plan's runs reordered by expected remaining cost, longest first (ties in the plan's
// order): with dynamic hand-out this keeps a long run from starting last.
Plan longest_first(const Plan& plan, const CostModel& model);

}  // namespace pois::campaign
