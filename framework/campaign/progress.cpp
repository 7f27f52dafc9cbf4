#include "campaign/progress.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "run/run_record.hpp"

namespace pois::campaign {

namespace {

std::string clock_text(double s) {
  if (!std::isfinite(s)) return "-";
  const auto t = static_cast<long long>(std::llround(std::max(0.0, s)));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

}  // namespace

std::string progress_line(const ProgressCounts& p) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "runs %llu done, %llu running, %llu failed, %llu left of %llu; CPU %.2f h; eta %s%s",
                static_cast<unsigned long long>(p.done), static_cast<unsigned long long>(p.running),
                static_cast<unsigned long long>(p.failed), static_cast<unsigned long long>(p.left()),
                static_cast<unsigned long long>(p.total), p.cpu_s / 3600, clock_text(p.eta_s).c_str(),
                p.measured ? "" : " (no run measured yet: 1 us per step assumed)");
  return buf;
}

ProgressTracker::ProgressTracker(const Plan& plan, std::size_t slots)
    : plan_(plan), model_(plan), slots_(slots) {
  // A sweep of millions of seeds is not costed run by run.
  if (plan.size > 100000) return;
  for (std::uint64_t k = 0; k < plan.size; ++k)
    rows_.push_back(read_progress_rows(plan.directory(plan.run(k))));
  completed_.assign(rows_.size(), false);
}

void ProgressTracker::ended(const PlannedRun& run, const RunEnd& end) {
  const std::size_t rows = read_progress_rows(plan_.directory(run));
  const std::size_t before = end.job < rows_.size() ? rows_[end.job] : 0;
  model_.add(run.group, rows > before ? rows - before : 0,
             seconds(end.usage.ru_utime) + seconds(end.usage.ru_stime));
  if (end.job < rows_.size()) {
    rows_[end.job] = rows;
    completed_[end.job] = completed_[end.job] || end.kind == EndKind::complete;
  }
}

ProgressCounts ProgressTracker::counts(const Tally& t) const {
  ProgressCounts p;
  p.total = t.planned;
  p.done = t.kept + t.complete;
  p.running = t.running;
  p.failed = t.failed + t.busy;
  p.cpu_s = model_.spent();
  p.measured = model_.measured_runs();
  if (rows_.empty()) {
    p.eta_s = std::numeric_limits<double>::quiet_NaN();
    return p;
  }
  // The expected cost of the runs not completed, spread over the slots.
  double left = 0;
  for (std::size_t k = 0; k < rows_.size(); ++k)
    if (!completed_[k]) left += model_.remaining(plan_.run(k), rows_[k]);
  p.eta_s = left / static_cast<double>(std::max<std::size_t>(1, slots_));
  return p;
}

ProgressCounts read_progress(const Plan& plan) {
  ProgressCounts p;
  p.total = plan.size;
  const CostModel model(plan);
  double left = 0;
  for (std::uint64_t k = 0; k < plan.size; ++k) {
    const PlannedRun r = plan.run(k);
    const RunInspection found = inspect_run(plan.directory(r), plan.iterations(r), false);
    if (found.state == RunState::complete)
      ++p.done;
    else if (found.state == RunState::running)
      ++p.running;
    else if (found.state == RunState::failed)
      ++p.failed;
    left += model.remaining(r, found.rows);
  }
  p.cpu_s = model.spent();
  p.measured = model.measured_runs();
  p.eta_s = left / static_cast<double>(std::max<std::uint64_t>(1, p.running));
  return p;
}

}  // namespace pois::campaign
