// `pois eval`: roll the learned policy out with one environment instance on this thread.
// Parameter-based runs act with the hyperpolicy's mean controller (or, with
// --stochastic, a controller sampled per episode); action-based runs with the mean action
// (or sampled actions). Episode e draws from Rng::derive(seed, evaluation_iteration, e,
// stream), an iteration index no training batch uses. --render FILE.svg records one
// episode (--episode K) and writes it as an animation (episode_animation.hpp).
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>

#include "campaign/statistics.hpp"
#include "checkpoint/atomic_file.hpp"
#include "checkpoint/checkpoint.hpp"
#include "commands.hpp"
#include "core/errors.hpp"
#include "episode_animation.hpp"
#include "loading.hpp"
#include "run/run_lock.hpp"
#include "run/run_loop.hpp"

namespace pois::app {

using campaign::mean_interval;
using campaign::MeanInterval;

namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t evaluation_iteration = std::numeric_limits<std::uint64_t>::max();

struct Source {
  fs::path run_directory;
  fs::path checkpoint;
};

Source locate(const std::string& source) {
  std::error_code ec;
  Source s;
  if (fs::is_directory(source, ec)) {
    s.run_directory = require_run_directory(source);
    s.checkpoint = latest_checkpoint(s.run_directory);
    if (s.checkpoint.empty())
      throw InputError({source, 0, 0}, "the run has no checkpoint (checkpoints/iteration-*.ckpt)");
    return s;
  }
  if (!fs::is_regular_file(source, ec))
    throw InputError({source, 0, 0}, "neither a run directory nor a checkpoint file");
  s.checkpoint = source;
  fs::path dir = fs::absolute(source).parent_path();
  if (dir.filename() == "checkpoints") dir = dir.parent_path();
  if (!fs::exists(dir / "manifest.toml", ec) || !fs::exists(dir / "progress.csv", ec))
    throw InputError({source, 0, 0}, "not a checkpoint in a run directory (" + dir.string() +
                                         " has no manifest.toml and progress.csv)");
  s.run_directory = dir;
  return s;
}

// Whether `file` would be written inside `directory`.
bool inside(const fs::path& file, const fs::path& directory) {
  std::error_code ec;
  const fs::path f = fs::weakly_canonical(fs::absolute(file), ec);
  const fs::path d = fs::weakly_canonical(fs::absolute(directory), ec);
  auto [d_end, f_at] = std::mismatch(d.begin(), d.end(), f.begin(), f.end());
  return d_end == d.end();
}

}  // namespace

int eval_command(const EvalOptions& options) {
  std::unique_ptr<Loaded> loaded;
  Checkpoint checkpoint;
  std::ofstream trace;
  std::optional<RunLock> lock;
  try {
    if (options.episodes < 1) throw InputError({"--episodes", 0, 0}, "must be at least 1");
    if (options.episode && options.render.empty())
      throw InputError({"--episode", 0, 0}, "chooses the episode --render draws; give --render FILE.svg too");
    if (options.episode && (*options.episode < 0 || *options.episode >= options.episodes))
      throw InputError({"--episode", 0, 0}, "must be in [0, " + std::to_string(options.episodes - 1) +
                                                "] (--episodes " + std::to_string(options.episodes) + ")");
    std::error_code ec;
    if (fs::is_regular_file(options.source, ec))
      read_checkpoint(options.source);  // names the file it refuses
    const Source source = locate(options.source);
    // A trace written into the run directory makes eval one of its writers.
    if (!options.trace.empty() && inside(options.trace, source.run_directory))
      lock.emplace(RunLock::acquire(source.run_directory, "eval --trace"));
    else if (!options.render.empty() && inside(options.render, source.run_directory))
      lock.emplace(RunLock::acquire(source.run_directory, "eval --render"));
    checkpoint = read_checkpoint(source.checkpoint);
    loaded =
        load_experiment((source.run_directory / "manifest.toml").string(), {"run.threads=1", "run.lanes=1"});
    if (checkpoint.manifest_fingerprint != manifest_fingerprint(loaded->manifest) ||
        checkpoint.parameters.size() != loaded->experiment->algorithm().parameters().size())
      throw InputError({source.checkpoint.string(), 0, 0},
                       "the checkpoint does not belong to the experiment of " +
                           (source.run_directory / "manifest.toml").string());
    if (!options.trace.empty()) {
      trace.open(options.trace, std::ios::binary | std::ios::trunc);
      if (!trace) throw InputError({"--trace", 0, 0}, "cannot write " + options.trace);
    }
    if (!options.render.empty()) {
      // Refused now rather than after the episodes (the file is written atomically at the end).
      const fs::path parent = fs::absolute(options.render).parent_path();
      if (!fs::is_directory(parent, ec) || ::access(parent.c_str(), W_OK) != 0 ||
          fs::is_directory(options.render, ec))
        throw InputError({"--render", 0, 0}, "cannot write " + options.render);
    }
  } catch (...) {
    return report_error(std::current_exception());
  }

  try {
    Experiment& e = *loaded->experiment;
    const RunSettings& run = loaded->manifest.run;
    const std::uint64_t seed = options.seed ? *options.seed : run.seed;
    Environment& env = e.environment();
    const auto no = static_cast<Eigen::Index>(env.observation_space().dim());
    const auto na = static_cast<Eigen::Index>(env.action_space().dim());
    const Eigen::VectorXd& x = checkpoint.parameters;
    Controller* controller = e.controller();
    ParameterDistribution* hyper = e.hyperpolicy();
    ActionPolicy* policy = e.action_policy();

    Eigen::MatrixXd observation(no, 1), action(na, 1), distribution(2 * na, 1);
    Eigen::MatrixXd theta(controller ? static_cast<Eigen::Index>(hyper->dimension()) : 0, 1);
    if (controller && !options.stochastic) hyper->mean(x, theta.col(0));
    if (trace) {
      trace << "episode,t";
      for (Eigen::Index i = 0; i < no; ++i) trace << ",observation_" << i;
      for (Eigen::Index i = 0; i < na; ++i) trace << ",action_" << i;
      trace << ",reward,terminal\n";
    }
    const std::int64_t rendered = options.render.empty() ? -1 : options.episode.value_or(0);
    EpisodeRecording recording;
    bool drawn = true;  // the task draws itself (until it says it does not)
    const auto record = [&](double ret) {
      if (drawn) {
        Scene scene;
        drawn = env.draw(0, scene);
        if (drawn) {
          if (!(recording.time_step > 0)) recording.time_step = scene.time_step;
          recording.scenes.push_back(std::move(scene));
        } else {
          recording.scenes.clear();
        }
      }
      const auto k = recording.observations.cols();
      recording.observations.conservativeResize(no, k + 1);
      recording.observations.col(k) = observation.col(0);
      recording.returns.push_back(ret);
    };
    std::vector<double> returns, discounted;
    std::size_t terminated = 0, steps = 0;
    for (std::int64_t episode = 0; episode < options.episodes; ++episode) {
      const auto ep = static_cast<std::uint64_t>(episode);
      Rng env_rng = Rng::derive(seed, evaluation_iteration, ep, Rng::environment);
      Rng eval_rng = Rng::derive(seed, evaluation_iteration, ep, Rng::evaluation);
      if (controller && options.stochastic) hyper->sample(x, eval_rng, theta.col(0));
      env.reset(0, env_rng, observation.data());
      double ret = 0, disc = 0, discount = 1;
      bool terminal = false;
      if (episode == rendered) record(ret);
      for (std::int64_t t = 0; t < run.horizon && !terminal; ++t) {
        if (controller) {
          controller->act(theta, observation, action);
        } else {
          policy->forward(x, observation, distribution);
          action = distribution.topRows(na);
          if (options.stochastic)
            for (Eigen::Index i = 0; i < na; ++i)
              action(i, 0) += std::exp(distribution(na + i, 0)) * eval_rng.normal();
        }
        if (trace) {
          trace << episode << "," << t;
          for (Eigen::Index i = 0; i < no; ++i) trace << "," << format_real(observation(i, 0));
          for (Eigen::Index i = 0; i < na; ++i) trace << "," << format_real(action(i, 0));
        }
        const std::uint8_t active = 1;
        double reward = 0;
        std::uint8_t done = 0;
        env.step(action.data(), &active, &env_rng, observation.data(), &reward, &done);
        terminal = done != 0;
        if (trace) trace << "," << format_real(reward) << "," << (terminal ? 1 : 0) << "\n";
        ret += reward;
        if (episode == rendered) record(ret);
        disc += discount * reward;
        discount *= run.gamma;
        ++steps;
      }
      terminated += terminal ? 1 : 0;
      returns.push_back(ret);
      discounted.push_back(disc);
    }
    if (trace) {
      trace.flush();
      if (!trace) throw std::runtime_error("cannot write " + options.trace);
    }
    if (rendered >= 0) {
      recording.title = e.description() + ", episode " + std::to_string(rendered) + " (" +
                        (options.stochastic ? "stochastic" : "deterministic") + ")";
      write_file_atomically(options.render, animated_svg(recording));
    }
    const MeanInterval m = mean_interval(returns);
    const MeanInterval d = mean_interval(discounted);
    std::printf("%s after %zu iterations (%s), %s policy, seed %llu\n", e.description().c_str(),
                checkpoint.measured_iterations, options.source.c_str(),
                options.stochastic ? "stochastic" : "deterministic", static_cast<unsigned long long>(seed));
    std::printf("episodes %zu, steps %zu, ended by the task %zu\n", m.n, steps, terminated);
    if (m.n >= 2)
      std::printf("mean return %.6g, 95%% CI [%.6g, %.6g] (Student t, %zu episodes)\n", m.mean,
                  m.mean - m.half_width, m.mean + m.half_width, m.n);
    else
      std::printf("mean return %.6g, 95%% CI - (an interval needs at least 2 episodes)\n", m.mean);
    if (run.gamma != 1.0) {
      if (d.n >= 2)
        std::printf("mean discounted return %.6g +- %.6g\n", d.mean, d.half_width);
      else
        std::printf("mean discounted return %.6g\n", d.mean);
    }
    if (!options.trace.empty()) std::printf("trace: %s\n", options.trace.c_str());
    if (rendered >= 0)
      std::printf("render: %s (episode %lld, %s)\n", options.render.c_str(), static_cast<long long>(rendered),
                  recording.scenes.empty() ? "observations against time; the task does not draw itself"
                                           : "the task's drawing");
    return exit_success;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::cerr << "pois: evaluation failed: " << e.what() << "\n";
    return exit_failure;
  }
}

}  // namespace pois::app
