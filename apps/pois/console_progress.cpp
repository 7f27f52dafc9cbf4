#include "console_progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "core/count.hpp"

namespace pois::app {

namespace {

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%02ld:%02ld", t / 60, t % 60);
  return buf;
}

// "-" where an iteration has no value (the last batch is measured, not optimised).
std::string value_text(double v, const char* format) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string rate_text(double steps_per_s) {
  char buf[32];
  if (steps_per_s >= 1e6)
    std::snprintf(buf, sizeof buf, "%.2f Msteps/s", steps_per_s / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.1f ksteps/s", steps_per_s / 1e3);
  return buf;
}

}  // namespace

bool live_console(std::FILE* out) {
  if (::isatty(::fileno(out)) == 0) return false;
  for (const char* launched : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(launched) != nullptr) return false;
  return true;
}

void ConsoleProgress::on_start(const Experiment& experiment) {
  const auto& run = experiment.manifest().run;
  if (!resumed_directory_.empty()) {
    const std::string on_ranks = ranks_ > 1 ? " on " + count(ranks_, "rank") : "";
    std::fprintf(out_, "resuming %s after iteration %zu%s\n", resumed_directory_.c_str(), resumed_rows_,
                 on_ranks.c_str());
  }
  std::fprintf(out_, "%s: %s x %s, horizon %lld, %s%s\n", experiment.description().c_str(),
               count(run.iterations, "iteration").c_str(), count(run.episodes, "episode").c_str(),
               static_cast<long long>(run.horizon), count(experiment.threads(), "thread").c_str(),
               ranks_text().c_str());
  std::fflush(out_);
  columns_ = experiment.progress_columns();
  session_start_ = Clock::now();
}

void ConsoleProgress::on_iteration(const IterationRecord& r) {
  if (!first_seen_) {
    first_seen_ = true;
    session_first_ = r.iteration - 1;
  }
  const double session_s = std::chrono::duration<double>(Clock::now() - session_start_).count();
  const std::size_t done = r.iteration - session_first_;
  const double eta = session_s / static_cast<double>(done) * static_cast<double>(r.iterations - r.iteration);
  // Steps of this batch over its sampling time: the environment's throughput.
  const double rate = r.sample_s > 0 ? static_cast<double>(r.batch_timesteps) / r.sample_s : 0.0;
  const int width = static_cast<int>(std::to_string(r.iterations).size());
  // The algorithm's own columns, as "  name value".
  std::string own;
  for (std::size_t k = 0; k < columns_.size(); ++k)
    own += "  " + columns_[k].name + " " +
           value_text(k < r.report.columns.size() ? r.report.columns[k] : std::nan(""), "%.4g");
  if (live_) {
    std::fprintf(out_, "\r\033[Kiter %*zu/%zu  return %.2f  bound %s  ess %s%s  %s%s  elapsed %s  eta %s",
                 width, r.iteration, r.iterations, r.return_mean, value_text(r.report.bound, "%.4g").c_str(),
                 value_text(r.report.ess, "%.1f").c_str(), own.c_str(), rate_text(rate).c_str(),
                 ranks_text().c_str(), clock_text(r.wall_s).c_str(), clock_text(eta).c_str());
    line_open_ = true;
  } else {
    std::fprintf(
        out_,
        "iter %*zu/%zu  return %10.2f +- %-9.2f [%.1f, %.1f]  bound %10s  ess %6s%s  %s%s  %7.2f s  eta %s\n",
        width, r.iteration, r.iterations, r.return_mean, r.return_std, r.return_min, r.return_max,
        value_text(r.report.bound, "%.4g").c_str(), value_text(r.report.ess, "%.1f").c_str(), own.c_str(),
        rate_text(rate).c_str(), ranks_text().c_str(), r.wall_s, clock_text(eta).c_str());
  }
  std::fflush(out_);
}

std::string ConsoleProgress::ranks_text() const {
  return ranks_ > 1 ? ", " + count(ranks_, "rank") : std::string();
}

void ConsoleProgress::on_event(const RunEvent& e) {
  if (e.kind != "repaired" && e.kind != "lock" && e.kind != "collapse") return;
  finish();
  std::fprintf(out_, "%s: %s\n", e.kind == "collapse" ? "warning" : e.kind.c_str(), e.message.c_str());
  std::fflush(out_);
}

void ConsoleProgress::finish() {
  if (line_open_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
  line_open_ = false;
}

}  // namespace pois::app
