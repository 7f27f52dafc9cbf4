#include "run/run_loop.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "core/version.hpp"

namespace pois {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

std::string json_string(const std::string& s) {
  std::ostringstream os;
  os << '"';
  for (unsigned char c : s) {
    if (c == '"' || c == '\\')
      os << '\\' << c;
    else if (c == '\n')
      os << "\\n";
    else if (c < 0x20)
      os << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
    else
      os << c;
  }
  os << '"';
  return os.str();
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

// Written to a temporary name and renamed, so a reader never sees half a file.
void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

void write_summary(const fs::path& dir, const Experiment& e, const RunOutcome& o) {
  std::ostringstream os;
  os << "{\n"
     << "  \"status\": " << json_string(o.status) << ",\n"
     << "  \"version\": " << json_string(version_text()) << ",\n"
     << "  \"experiment\": " << json_string(e.description()) << ",\n"
     << "  \"iterations\": " << o.iterations << ",\n"
     << "  \"episodes\": " << o.episodes << ",\n"
     << "  \"timesteps\": " << o.timesteps << ",\n"
     << "  \"wall_s\": " << json_number(o.wall_s) << ",\n"
     << "  \"last_return_mean\": " << json_number(o.last_return_mean) << ",\n";
  if (!o.error.empty()) os << "  \"error\": " << json_string(o.error) << ",\n";
  os << "  \"parameters\": [";
  const Eigen::VectorXd& x = const_cast<Experiment&>(e).algorithm().parameters();
  for (Eigen::Index i = 0; i < x.size(); ++i) os << (i ? ", " : "") << json_number(x[i]);
  os << "]\n}\n";
  write_atomically(dir / "summary.json", os.str());
}

}  // namespace

const std::vector<std::string>& progress_columns() {
  static const std::vector<std::string> columns = {
      "iteration",     "episodes",   "timesteps",  "return_mean",  "return_std",         "return_min",
      "return_max",    "wall_s",     "bound",      "bound_start",  "estimate",           "divergence",
      "ess",           "gradient_norm", "step_size", "offline_iterations", "evaluations", "rollbacks",
      "sample_s",      "optimize_s"};
  return columns;
}

RunOutcome run_experiment(Experiment& experiment, const fs::path& directory, RunObserver* observer,
                          const std::atomic<bool>* stop) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw std::runtime_error("cannot create run directory " + directory.string() + ": " + ec.message());
  write_atomically(directory / "manifest.toml", to_toml(experiment.manifest()));
  const fs::path progress_path = directory / "progress.csv";
  std::ofstream progress(progress_path, std::ios::binary | std::ios::trunc);
  if (!progress) throw std::runtime_error("cannot write " + progress_path.string());
  for (std::size_t i = 0; i < progress_columns().size(); ++i) progress << (i ? "," : "") << progress_columns()[i];
  progress << "\n" << std::flush;

  RunOutcome outcome;
  outcome.status = "running";
  write_summary(directory, experiment, outcome);
  if (observer) observer->on_start(experiment);

  const auto& run = experiment.manifest().run;
  const auto start = Clock::now();
  try {
    for (std::size_t it = 0; it < static_cast<std::size_t>(run.iterations); ++it) {
      if (stop && stop->load()) {
        outcome.status = "interrupted";
        break;
      }
      IterationRecord rec;
      rec.iteration = it + 1;
      rec.iterations = static_cast<std::size_t>(run.iterations);
      auto t0 = Clock::now();
      Batch& batch = experiment.batch();
      experiment.sampler().collect(it, experiment.algorithm().parameters(), batch);
      rec.sample_s = seconds_since(t0);

      const Eigen::VectorXd& r = batch.undiscounted_returns;
      rec.return_mean = r.mean();
      rec.return_std = std::sqrt((r.array() - rec.return_mean).square().mean());
      rec.return_min = r.minCoeff();
      rec.return_max = r.maxCoeff();
      outcome.episodes += batch.episodes();
      outcome.timesteps += batch.timesteps();
      rec.episodes = outcome.episodes;
      rec.timesteps = outcome.timesteps;

      t0 = Clock::now();
      // The last batch is only measured: its update would have no batch to show it.
      if (it + 1 < static_cast<std::size_t>(run.iterations)) rec.report = experiment.algorithm().update(batch);
      rec.optimize_s = seconds_since(t0);
      rec.wall_s = seconds_since(start);

      const IterationReport& p = rec.report;
      progress << rec.iteration << "," << rec.episodes << "," << rec.timesteps << "," << csv_number(rec.return_mean)
               << "," << csv_number(rec.return_std) << "," << csv_number(rec.return_min) << ","
               << csv_number(rec.return_max) << "," << csv_number(rec.wall_s) << "," << csv_number(p.bound) << ","
               << csv_number(p.bound_start) << "," << csv_number(p.estimate) << "," << csv_number(p.divergence)
               << "," << csv_number(p.ess) << "," << csv_number(p.gradient_norm) << "," << csv_number(p.step_size)
               << "," << p.offline_iterations << "," << p.evaluations << "," << p.rollbacks << ","
               << csv_number(rec.sample_s) << "," << csv_number(rec.optimize_s) << "\n"
               << std::flush;
      if (!progress) throw std::runtime_error("cannot write " + progress_path.string());
      outcome.iterations = rec.iteration;
      outcome.last_return_mean = rec.return_mean;
      if (observer) observer->on_iteration(rec);
    }
    if (outcome.status == "running") outcome.status = "complete";
  } catch (const std::exception& e) {
    outcome.status = "failed";
    outcome.error = e.what();
    outcome.wall_s = seconds_since(start);
    write_summary(directory, experiment, outcome);
    throw;
  }
  outcome.wall_s = seconds_since(start);
  write_summary(directory, experiment, outcome);
  return outcome;
}

}  // namespace pois
