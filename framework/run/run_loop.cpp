#include "run/run_loop.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "checkpoint/atomic_file.hpp"
#include "core/errors.hpp"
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

std::uint64_t manifest_fingerprint(const ResolvedManifest& manifest) {
  return fnv1a64(results_toml(manifest));
}

namespace {

class EventLog {
 public:
  EventLog(const fs::path& path, bool append, RunObserver* observer) : path_(path), observer_(observer) {
    out_.open(path, std::ios::binary | (append ? std::ios::app : std::ios::trunc));
    if (!out_) throw std::runtime_error("cannot write " + path.string());
  }
  void add(std::size_t iteration, double wall_s, const std::string& kind, const std::string& message) {
    out_ << "{\"iteration\": " << iteration << ", \"wall_s\": " << (std::isfinite(wall_s) ? format_real(wall_s) : "null")
         << ", \"kind\": " << json_string(kind) << ", \"message\": " << json_string(message) << "}\n"
         << std::flush;
    if (!out_) throw std::runtime_error("cannot write " + path_.string());
    if (observer_) observer_->on_event({iteration, wall_s, kind, message});
  }

 private:
  fs::path path_;
  RunObserver* observer_;
  std::ofstream out_;
};

// Keeps the header and the first `rows` rows of a progress.csv being resumed.
std::string progress_prefix(const fs::path& path, std::size_t rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path.string(), 0, 0}, "cannot read the run's progress.csv");
  std::string line, kept;
  std::size_t n = 0;
  if (!std::getline(in, line)) throw InputError({path.string(), 0, 0}, "empty progress.csv");
  kept = line + "\n";
  while (n < rows && std::getline(in, line)) {
    kept += line + "\n";
    ++n;
  }
  if (n < rows)
    throw InputError({path.string(), 0, 0}, "has " + std::to_string(n) + " rows; the checkpoint needs " +
                                                std::to_string(rows));
  return kept;
}

}  // namespace

RunOutcome run_experiment(Experiment& experiment, const fs::path& directory, RunObserver* observer,
                          const std::atomic<bool>* stop) {
  RunControl control;
  control.stop = stop;
  return run_experiment(experiment, directory, observer, control);
}

RunOutcome run_experiment(Experiment& experiment, const fs::path& directory, RunObserver* observer,
                          const RunControl& control) {
  const auto& run = experiment.manifest().run;
  const Checkpoint* resume = control.resume;
  const std::uint64_t fingerprint = manifest_fingerprint(experiment.manifest());
  const char* behaviour =
      experiment.algorithm().behaviour() == Behaviour::parameter_based ? "parameter-based" : "action-based";
  const auto n_iterations = static_cast<std::size_t>(run.iterations);
  if (resume) {
    const std::string where = (directory / "checkpoints").string();
    if (resume->manifest_fingerprint != fingerprint || resume->algorithm != experiment.manifest().algorithm->name)
      throw InputError({where, 0, 0}, "the checkpoint was written by a different experiment than " +
                                          (directory / "manifest.toml").string() + " describes");
    if (resume->parameters.size() != experiment.algorithm().parameters().size())
      throw InputError({where, 0, 0}, "the checkpoint has " + std::to_string(resume->parameters.size()) +
                                          " parameters; the experiment has " +
                                          std::to_string(experiment.algorithm().parameters().size()));
    if (resume->measured_iterations >= n_iterations)
      throw InputError({"run.iterations", 0, 0}, "the run already has " + std::to_string(resume->measured_iterations) +
                                                     " iterations; resume with --set run.iterations=N, N > " +
                                                     std::to_string(resume->measured_iterations));
  }

  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw std::runtime_error("cannot create run directory " + directory.string() + ": " + ec.message());
  write_atomically(directory / "manifest.toml", to_toml(experiment.manifest()));
  const fs::path progress_path = directory / "progress.csv";
  std::ofstream progress;
  if (resume) {
    write_file_atomically(progress_path, progress_prefix(progress_path, resume->iteration));
    progress.open(progress_path, std::ios::binary | std::ios::app);
    if (!progress) throw std::runtime_error("cannot write " + progress_path.string());
  } else {
    progress.open(progress_path, std::ios::binary | std::ios::trunc);
    if (!progress) throw std::runtime_error("cannot write " + progress_path.string());
    for (std::size_t i = 0; i < progress_columns().size(); ++i) progress << (i ? "," : "") << progress_columns()[i];
    progress << "\n" << std::flush;
  }
  EventLog events(directory / "events.jsonl", resume != nullptr, observer);

  RunOutcome outcome;
  outcome.status = "running";
  std::size_t first = 0;
  double wall_before = 0;  // of the run's earlier sessions
  if (resume) {
    experiment.algorithm().set_parameters(resume->parameters);
    first = resume->iteration;
    outcome.episodes = resume->episodes;
    outcome.timesteps = resume->timesteps;
    outcome.iterations = first;
    wall_before = resume->wall_s;
  }
  write_summary(directory, experiment, outcome);
  if (observer) observer->on_start(experiment);
  if (resume)
    events.add(first, wall_before, "resumed",
               "resumed after iteration " + std::to_string(first) + " of " + std::to_string(n_iterations));

  // State after `updated` updated iterations, counters through that row.
  std::size_t saved_episodes = outcome.episodes, saved_timesteps = outcome.timesteps;
  double saved_wall = wall_before;
  const auto start = Clock::now();
  auto wall = [&] { return wall_before + seconds_since(start); };
  auto save = [&](std::size_t updated, std::size_t measured) {
    Checkpoint c;
    c.algorithm = experiment.manifest().algorithm->name;
    c.behaviour = behaviour;
    c.manifest_fingerprint = fingerprint;
    c.iteration = updated;
    c.measured_iterations = measured;
    c.episodes = saved_episodes;
    c.timesteps = saved_timesteps;
    c.wall_s = saved_wall;
    c.rng_seed = run.seed;
    c.parameters = experiment.algorithm().parameters();
    const fs::path path = checkpoint_path(directory, measured);
    write_checkpoint(path, c);
    outcome.checkpoint = path;
    events.add(measured, wall(), "checkpoint", path.filename().string());
  };

  try {
    for (std::size_t it = first; it < n_iterations; ++it) {
      if (control.stop && control.stop->load()) {
        outcome.status = "interrupted";
        break;
      }
      IterationRecord rec;
      rec.iteration = it + 1;
      rec.iterations = n_iterations;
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
      rec.batch_timesteps = batch.timesteps();

      t0 = Clock::now();
      // The last batch is only measured: its update would have no batch to show it.
      const bool update = it + 1 < n_iterations;
      if (update) rec.report = experiment.algorithm().update(batch);
      rec.optimize_s = seconds_since(t0);
      rec.wall_s = wall();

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
      for (const auto& e : p.events) events.add(rec.iteration, rec.wall_s, "algorithm", e);
      if (p.rollbacks > 0)
        events.add(rec.iteration, rec.wall_s, "rollback",
                   std::to_string(p.rollbacks) + " non-finite evaluation" + (p.rollbacks == 1 ? "" : "s") +
                       " rolled back");
      if (observer) observer->on_iteration(rec);
      if (update) {
        saved_episodes = outcome.episodes;
        saved_timesteps = outcome.timesteps;
        saved_wall = rec.wall_s;
        if (run.checkpoint_every > 0 && rec.iteration % static_cast<std::size_t>(run.checkpoint_every) == 0)
          save(rec.iteration, rec.iteration);
      }
    }
    if (outcome.status == "running") {
      outcome.status = "complete";
      // Parameters are those of the last batch, which was measured and not updated.
      save(n_iterations - 1, n_iterations);
      events.add(n_iterations, wall(), "complete", "run complete");
    } else {
      save(outcome.iterations, outcome.iterations);
      events.add(outcome.iterations, wall(), "interrupted",
                 "stopped after iteration " + std::to_string(outcome.iterations) + " of " +
                     std::to_string(n_iterations));
    }
  } catch (const std::exception& e) {
    outcome.status = "failed";
    outcome.error = e.what();
    outcome.wall_s = wall();
    try {
      events.add(outcome.iterations, outcome.wall_s, "failed", e.what());
    } catch (const std::exception&) {
    }
    write_summary(directory, experiment, outcome);
    throw;
  }
  outcome.wall_s = wall();
  write_summary(directory, experiment, outcome);
  return outcome;
}

}  // namespace pois
