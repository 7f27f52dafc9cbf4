#include "console_progress.hpp"

#include <cmath>

namespace pois::app {

void ConsoleProgress::on_start(const Experiment& experiment) {
  const auto& run = experiment.manifest().run;
  std::fprintf(out_, "%s: %lld iterations x %lld episodes, horizon %lld, %zu thread%s\n",
               experiment.description().c_str(), static_cast<long long>(run.iterations),
               static_cast<long long>(run.episodes), static_cast<long long>(run.horizon), experiment.threads(),
               experiment.threads() == 1 ? "" : "s");
  std::fflush(out_);
}

void ConsoleProgress::on_iteration(const IterationRecord& r) {
  const int width = static_cast<int>(std::to_string(r.iterations).size());
  const double rate = r.sample_s > 0 ? (static_cast<double>(r.timesteps) / r.wall_s) : 0.0;
  std::fprintf(out_, "iter %*zu/%zu  return %10.2f +- %-9.2f [%.1f, %.1f]  bound %10.4g  ess %6.1f  %5.2f Msteps/s  %7.2f s\n",
               width, r.iteration, r.iterations, r.return_mean, r.return_std, r.return_min, r.return_max,
               r.report.bound, r.report.ess, rate / 1e6, r.wall_s);
  std::fflush(out_);
}

}  // namespace pois::app
