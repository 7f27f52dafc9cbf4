// A campaign's progress in one line: runs done, running, failed and left of the total, the
// CPU hours spent so far (cost.csv of every run plus the processes ended since), and the
// time left as the cost model expects it. `pois study` keeps it live; `pois study --status
// DIR` computes the same from the directory alone.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "campaign/campaign.hpp"
#include "campaign/cost_model.hpp"

namespace pois::campaign {

struct ProgressCounts {
  std::uint64_t total = 0, done = 0, running = 0, failed = 0;
  double cpu_s = 0;          // spent so far
  double eta_s = 0;          // expected wall seconds left (NaN: nothing to estimate from)
  std::size_t measured = 0;  // runs the cost model measured
  std::uint64_t left() const { return total - std::min(total, done + running + failed); }
};

// "runs 12 done, 2 running, 0 failed, 166 left of 180; CPU 0.52 h; eta 1:23:45".
std::string progress_line(const ProgressCounts& p);

// Keeps the counts of a running campaign (an observer's view of its Tally and ends).
class ProgressTracker {
 public:
  // `slots`: runs at once (the ETA divides the expected CPU time left by it).
  ProgressTracker(const Plan& plan, std::size_t slots);
  // A run's process ended: its cost joins the model (so later estimates use it).
  void ended(const PlannedRun& run, const RunEnd& end);
  ProgressCounts counts(const Tally& t) const;

 private:
  const Plan& plan_;
  CostModel model_;
  std::size_t slots_;
  // Per run of the plan (plans of at most 100 000 runs): its rows at the start, and whether
  // it has completed since.
  std::vector<std::size_t> rows_;
  std::vector<bool> completed_;
};

// The counts of the study planned in `plan` read from its directories alone (nothing is
// locked or written): runs with their budget are done, runs whose lock names a process are
// running, failed ones failed.
ProgressCounts read_progress(const Plan& plan);

}  // namespace pois::campaign
