#include "run/run_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/count.hpp"
#include "core/errors.hpp"
#include "pois/params.hpp"

namespace pois {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Samples batch `it` and measures its returns.
IterationRecord sample(Experiment& experiment, std::size_t it, std::size_t n_iterations,
                       RunOutcome& outcome) {
  IterationRecord rec;
  rec.iteration = it + 1;
  rec.iterations = n_iterations;
  const auto t0 = Clock::now();
  Batch& batch = experiment.batch();
  try {
    experiment.sampler().collect(it, experiment.algorithm().parameters(), batch);
  } catch (const ComponentError& e) {
    throw e.within("iteration " + std::to_string(rec.iteration));
  }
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
  return rec;
}

// "divergence = inf, bound = -inf": the diagnostics that overflowed (NaN means not computed).
std::string infinite_diagnostics(const IterationReport& p, const ExtraColumns& extra) {
  std::string text;
  const auto add = [&](const std::string& name, double v) {
    if (std::isinf(v)) text += (text.empty() ? "" : ", ") + name + " = " + (v > 0 ? "inf" : "-inf");
  };
  for (const auto& c : progress_table())
    if (const auto* field = std::get_if<double IterationReport::*>(&c.field)) add(c.name, p.**field);
  for (std::size_t k = 0; k < extra.size() && k < p.columns.size(); ++k) add(extra[k].name, p.columns[k]);
  return text;
}

// The row's columns after the common ones (Experiment::progress_columns): the batch's
// deviations, then the algorithm's own, each padded with NaN to its declared count.
std::vector<double> row_columns(const Experiment& experiment, std::vector<double> deviations,
                                std::vector<double> own) {
  const std::size_t own_count = experiment.manifest().algorithm->columns.size();
  own.resize(own_count, std::numeric_limits<double>::quiet_NaN());
  deviations.resize(experiment.progress_columns().size() - own_count,
                    std::numeric_limits<double>::quiet_NaN());
  deviations.insert(deviations.end(), own.begin(), own.end());
  return deviations;
}

// A "collapse" event (and the console's warning) when every deviation of the batch's
// distribution is below run.collapse_warning: exploration has stopped, and a stochastic
// evaluation acts as the mean. Returns whether it reported.
template <class Emit>
bool report_collapse(const Experiment& experiment, const IterationRecord& rec, const Emit& emit) {
  const double threshold = experiment.manifest().run.collapse_warning;
  const auto& names = experiment.progress_columns();
  const auto max =
      std::find_if(names.begin(), names.end(), [](const ReportColumn& c) { return c.name == "sigma_max"; });
  if (!(threshold > 0.0) || max == names.end()) return false;
  const double largest = rec.report.columns[static_cast<std::size_t>(max - names.begin())];
  if (!(largest < threshold)) return false;
  const bool action_based = experiment.manifest().algorithm->behaviour == Behaviour::action_based;
  emit(rec.iteration, rec.wall_s, "collapse",
       std::string("every deviation of the ") + (action_based ? "policy" : "hyperpolicy") + " is below " +
           format_real(threshold) + " (run.collapse_warning; the largest is " + format_real(largest) +
           "): exploration has stopped, and eval --stochastic acts as the mean");
  return true;
}

RunSummary summary_of(Experiment& experiment, const RunOutcome& o) {
  return {o.status,
          experiment.description(),
          o.iterations,
          o.episodes,
          o.timesteps,
          o.wall_s,
          o.last_return_mean,
          o.error,
          experiment.algorithm().parameters()};
}

// Whether to stop before the next iteration: this process's flag, or any rank's; the
// outcome records the signal that asked.
bool stop_requested(const RunControl& control, RunOutcome& outcome) {
  const bool local = control.stop && control.stop->load();
  const int signal = local && control.stop_signal ? control.stop_signal->load() : 0;
  if (!control.communicator) {
    outcome.stop_signal = signal;
    return local;
  }
  const Agreement a = agree(*control.communicator, "", local, signal);
  outcome.stop_signal = a.signal;
  return a.stop;
}

// The update; with ranks, its failure on any rank stops every rank (RankFailure).
IterationReport update_agreed(Experiment& experiment, Communicator* communicator) {
  if (!communicator) return experiment.algorithm().update(experiment.batch());
  IterationReport report;
  std::string error;
  try {
    report = experiment.algorithm().update(experiment.batch());
  } catch (const std::exception& e) {
    if (experiment.collective_update()) communicator->abandon(e.what());
    error = e.what();
  }
  agree(*communicator, error);
  return report;
}

}  // namespace

IterationReport update_iteration(Experiment& experiment, Communicator* communicator, std::size_t iteration) {
  try {
    return update_agreed(experiment, communicator);
  } catch (const ComponentError& e) {
    throw e.within("iteration " + std::to_string(iteration) + " (update)");
  }
}

RunOutcome follow_experiment(Experiment& experiment, const RunControl& control) {
  const auto n_iterations = static_cast<std::size_t>(experiment.manifest().run.iterations);
  RunOutcome outcome;
  outcome.status = "running";
  std::size_t first = 0;
  if (control.resume) {
    experiment.algorithm().set_parameters(control.resume->parameters);
    experiment.algorithm().restore(control.resume->algorithm_state);
    first = control.resume->iteration;
    outcome.episodes = control.resume->episodes;
    outcome.timesteps = control.resume->timesteps;
  }
  outcome.iterations = first;
  for (std::size_t it = first; it < n_iterations && outcome.status == "running"; ++it) {
    if (stop_requested(control, outcome)) {
      outcome.status = "interrupted";
      break;
    }
    const IterationRecord rec = sample(experiment, it, n_iterations, outcome);
    const bool finite =
        std::isfinite(rec.return_mean) && std::isfinite(rec.return_min) && std::isfinite(rec.return_max);
    if (finite && it + 1 < n_iterations) update_agreed(experiment, control.communicator);
    outcome.iterations = rec.iteration;
    outcome.last_return_mean = rec.return_mean;
    if (!finite) outcome.status = "failed";
  }
  if (outcome.status == "running") outcome.status = "complete";
  return outcome;
}

std::uint64_t manifest_fingerprint(const ResolvedManifest& manifest) {
  return fnv1a64(results_toml(manifest));
}

RunOutcome run_experiment(Experiment& experiment, const fs::path& directory, RunObserver* observer,
                          const std::atomic<bool>* stop) {
  RunControl control;
  control.stop = stop;
  return run_experiment(experiment, directory, observer, control);
}

RunOutcome run_experiment(Experiment& experiment, const fs::path& directory, RunObserver* observer,
                          const RunControl& control) {
  RunDirectory dir(RunLock::acquire(directory, control.resume ? "resume" : "run"));
  return run_experiment(experiment, dir, observer, control);
}

void check_resumable(const Experiment& experiment, const fs::path& directory, const Checkpoint& c) {
  const std::string where = (directory / "checkpoints").string();
  if (c.manifest_fingerprint != manifest_fingerprint(experiment.manifest()) ||
      c.algorithm != experiment.manifest().algorithm->name)
    throw InputError({where, 0, 0}, "the checkpoint was written by a different experiment than " +
                                        (directory / "manifest.toml").string() + " describes");
  if (c.parameters.size() != experiment.algorithm().parameters().size())
    throw InputError({where, 0, 0}, "the checkpoint has " + std::to_string(c.parameters.size()) +
                                        " parameters; the experiment has " +
                                        std::to_string(experiment.algorithm().parameters().size()));
  if (c.measured_iterations >= static_cast<std::size_t>(experiment.manifest().run.iterations))
    throw InputError({"run.iterations", 0, 0}, "the run already has " +
                                                   std::to_string(c.measured_iterations) +
                                                   " iterations; resume with --set run.iterations=N, N > " +
                                                   std::to_string(c.measured_iterations));
}

RunOutcome run_experiment(Experiment& experiment, RunDirectory& dir, RunObserver* observer,
                          const RunControl& control) {
  const auto& run = experiment.manifest().run;
  const auto n_iterations = static_cast<std::size_t>(run.iterations);
  const std::uint64_t fingerprint = manifest_fingerprint(experiment.manifest());
  RunOutcome outcome;
  outcome.status = "running";
  std::size_t first = 0;
  double wall_before = 0;  // of the run's earlier sessions
  ResumePoint resumed;
  dir.set_extra_columns(experiment.progress_columns());
  bool collapse_reported = false;  // once per session
  if (control.resume) {
    check_resumable(experiment, dir.path(), *control.resume);
    resumed =
        dir.resume(*control.resume, control.resume_path.empty()
                                        ? checkpoint_path(dir.path(), control.resume->measured_iterations)
                                        : control.resume_path);
    const Checkpoint& c = resumed.checkpoint;
    experiment.algorithm().set_parameters(c.parameters);
    try {
      experiment.algorithm().restore(c.algorithm_state);
    } catch (const std::invalid_argument& e) {
      throw InputError({(dir.path() / "checkpoints").string(), 0, 0}, e.what());
    }
    first = c.iteration;
    outcome.episodes = c.episodes;
    outcome.timesteps = c.timesteps;
    outcome.iterations = first;
    wall_before = c.wall_s;
  } else {
    dir.start();
  }
  dir.write_manifest(to_toml(experiment.manifest()));
  // Room for the last summary.json and events when the disk fills up.
  dir.reserve_space(16384 + 48 * static_cast<std::size_t>(experiment.algorithm().parameters().size()));
  dir.write_summary(summary_of(experiment, outcome));
  if (observer) observer->on_start(experiment);

  const auto start = Clock::now();
  auto wall = [&] { return wall_before + seconds_since(start); };
  auto emit = [&](std::size_t iteration, double wall_s, const std::string& kind, const std::string& message) {
    const RunEvent e{iteration, wall_s, kind, message};
    dir.append_event(e);
    if (observer) observer->on_event(e);
  };
  if (const RunLock& lock = dir.lock(); lock.stale_pid() != 0)
    emit(first, wall_before, "lock",
         "took over the lock of pois process " + std::to_string(lock.stale_pid()) +
             (lock.stale_command().empty() ? "" : " (" + lock.stale_command() + ")") +
             ", which ended without releasing it");
  for (const auto& repair : resumed.repairs) emit(first, wall_before, "repaired", repair);
  if (control.resume)
    emit(first, wall_before, "resumed",
         "resumed after iteration " + std::to_string(first) + " of " + std::to_string(n_iterations) +
             (resumed.recomputed_rows
                  ? " (computing " + count(resumed.recomputed_rows, "later row") + " again)"
                  : ""));

  // The state after `updated` updated iterations, with the counters through that row.
  std::size_t saved_episodes = outcome.episodes, saved_timesteps = outcome.timesteps;
  double saved_wall = wall_before;
  auto save = [&](std::size_t updated, std::size_t measured) {
    Checkpoint c;
    c.algorithm = experiment.manifest().algorithm->name;
    c.behaviour =
        experiment.algorithm().behaviour() == Behaviour::parameter_based ? "parameter-based" : "action-based";
    c.manifest_fingerprint = fingerprint;
    c.iteration = updated;
    c.measured_iterations = measured;
    c.episodes = saved_episodes;
    c.timesteps = saved_timesteps;
    c.wall_s = saved_wall;
    c.rng_seed = run.seed;
    c.parameters = experiment.algorithm().parameters();
    c.algorithm_state = experiment.algorithm().state();
    // What read_checkpoint refuses is never written: a run cannot continue from it.
    for (Eigen::Index i = 0; i < c.parameters.size(); ++i)
      if (!std::isfinite(c.parameters[i]))
        throw std::runtime_error("iteration " + std::to_string(updated) + ": parameter " + std::to_string(i) +
                                 " is " + format_real(c.parameters[i]) +
                                 "; the run stops without a checkpoint of non-finite parameters");
    outcome.checkpoint = dir.save_checkpoint(c);
    emit(measured, wall(), "checkpoint", outcome.checkpoint.filename().string());
  };

  // The iteration in progress (1-based, as in progress.csv): what a failure is reported at.
  std::size_t current = first;
  try {
    for (std::size_t it = first; it < n_iterations && outcome.status == "running"; ++it) {
      if (stop_requested(control, outcome)) {
        outcome.status = "interrupted";
        break;
      }
      current = it + 1;
      IterationRecord rec = sample(experiment, it, n_iterations, outcome);
      // Of the distribution that collected the batch, before the update moves it.
      std::vector<double> deviations =
          experiment.deviations(experiment.algorithm().parameters(), experiment.batch());
      // A batch without finite returns has nothing to learn from: it ends the run.
      const bool finite =
          std::isfinite(rec.return_mean) && std::isfinite(rec.return_min) && std::isfinite(rec.return_max);
      // The last batch is only measured: its update would have no batch to show it.
      const bool update = finite && it + 1 < n_iterations;
      const auto t0 = Clock::now();
      if (update) rec.report = update_iteration(experiment, control.communicator, current);
      rec.optimize_s = seconds_since(t0);
      rec.report.columns = row_columns(experiment, std::move(deviations), std::move(rec.report.columns));
      rec.wall_s = wall();
      // Before its row: a row in progress.csv always has its batch file.
      if (run.save_batches) dir.write_batch(rec, experiment.batch(), experiment.manifest().algorithm->name);
      dir.append_row(rec);
      outcome.iterations = rec.iteration;
      outcome.last_return_mean = rec.return_mean;

      const IterationReport& p = rec.report;
      for (const auto& e : p.events) emit(rec.iteration, rec.wall_s, "algorithm", e);
      if (p.rollbacks > 0)
        emit(rec.iteration, rec.wall_s, "rollback",
             count(p.rollbacks, "non-finite evaluation") + " rolled back");
      if (const std::string inf = infinite_diagnostics(p, experiment.progress_columns()); !inf.empty())
        emit(rec.iteration, rec.wall_s, "non-finite", inf + " at the accepted point");
      if (!collapse_reported) collapse_reported = report_collapse(experiment, rec, emit);
      if (observer) observer->on_iteration(rec);
      if (!finite) {
        outcome.status = "failed";
        outcome.error = "iteration " + std::to_string(rec.iteration) +
                        ": the batch's returns are not finite (mean " + format_real(rec.return_mean) +
                        ", min " + format_real(rec.return_min) + ", max " + format_real(rec.return_max) +
                        "); the run stops";
      } else if (update) {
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
      emit(n_iterations, wall(), "complete", "run complete");
    } else if (outcome.status == "interrupted") {
      save(outcome.iterations, outcome.iterations);
      emit(outcome.iterations, wall(), "interrupted",
           "stopped after iteration " + std::to_string(outcome.iterations) + " of " +
               std::to_string(n_iterations));
    } else {
      emit(outcome.iterations, wall(), "failed", outcome.error);
    }
  } catch (const std::exception& e) {
    outcome.status = "failed";
    outcome.error = e.what();
    outcome.wall_s = wall();
    // A full disk may be why: the reserve gives the last writes their room.
    dir.release_space();
    try {
      emit(current, outcome.wall_s, "failed", e.what());
    } catch (const std::exception&) {
    }
    try {
      dir.write_summary(summary_of(experiment, outcome));
    } catch (const std::exception& also) {
      throw std::runtime_error(std::string(e.what()) +
                               "; summary.json is not updated either: " + also.what());
    }
    throw;
  }
  outcome.wall_s = wall();
  dir.release_space();
  dir.write_summary(summary_of(experiment, outcome));
  return outcome;
}

}  // namespace pois
