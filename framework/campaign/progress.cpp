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

// Expected CPU seconds of the runs not done, from their rows so far.
double expected_left(const Plan& plan, const CostModel& model, std::vector<double>* each) {
  double sum = 0;
  for (std::uint64_t k = 0; k < plan.size; ++k) {
    const PlannedRun r = plan.run(k);
    const double c = model.remaining(r, read_progress_rows(plan.directory(r)));
    if (each) each->push_back(c);
    sum += c;
  }
  return sum;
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
  if (plan.size <= 100000) expected_s_ = expected_left(plan, model_, &remaining_);
}

void ProgressTracker::ended(const PlannedRun&, const RunEnd& end) {
  ended_s_ += seconds(end.usage.ru_utime) + seconds(end.usage.ru_stime);
  if (end.job < remaining_.size() && end.kind == EndKind::complete) ended_expected_s_ += remaining_[end.job];
}

ProgressCounts ProgressTracker::counts(const Tally& t) const {
  ProgressCounts p;
  p.total = t.planned;
  p.done = t.kept + t.complete;
  p.running = t.running;
  p.failed = t.failed + t.busy;
  p.cpu_s = model_.spent() + ended_s_;
  p.measured = model_.measured_runs();
  if (remaining_.empty()) {
    p.eta_s = std::numeric_limits<double>::quiet_NaN();
    return p;
  }
  // The expected cost of the runs that have not ended, spread over the slots.
  const double left = std::max(0.0, expected_s_ - ended_expected_s_);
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
