// `pois eval`: roll the learned policy out with one environment instance on this thread.
// Parameter-based runs act with the hyperpolicy's mean controller (or, with
// --stochastic, a controller sampled per episode); action-based runs with the mean action
// (or sampled actions). Episode e draws from Rng::derive(seed, evaluation_iteration, e,
// stream), an iteration index no training batch uses. --render FILE.svg records one
// episode (--episode K) and writes it as an animation (episode_animation.hpp); --frame K
// and --filmstrip N write stills instead, and FILE.png a still converted to PNG.
#include <fcntl.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>

#include "campaign/statistics.hpp"
#include "checkpoint/atomic_file.hpp"
#include "checkpoint/checkpoint.hpp"
#include "commands.hpp"
#include "core/count.hpp"
#include "core/errors.hpp"
#include "core/regular_file.hpp"
#include "episode_animation.hpp"
#include "figure_file.hpp"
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

// Whether `file`'s directory entry would be inside `directory` (a link there points
// elsewhere, but is the run's to refuse, so its own directory counts, not its target's).
bool inside(const fs::path& file, const fs::path& directory) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(file).lexically_normal();
  const fs::path f = fs::weakly_canonical(absolute.parent_path(), ec) / absolute.filename();
  const fs::path d = fs::weakly_canonical(fs::absolute(directory), ec);
  auto [d_end, f_at] = std::mismatch(d.begin(), d.end(), f.begin(), f.end());
  return d_end == d.end();
}

// The trace as a stream on a descriptor, for a trace inside the run directory, opened
// without following a link (open_regular_file).
class DescriptorBuffer : public std::streambuf {
 public:
  explicit DescriptorBuffer(int fd) : fd_(fd) { setp(buffer_, buffer_ + sizeof buffer_); }
  ~DescriptorBuffer() override {
    sync();
    ::close(fd_);
  }
  DescriptorBuffer(const DescriptorBuffer&) = delete;
  DescriptorBuffer& operator=(const DescriptorBuffer&) = delete;

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    for (char* at = pbase(); at < pptr();) {
      const ssize_t n = ::write(fd_, at, static_cast<std::size_t>(pptr() - at));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      at += n;
    }
    setp(buffer_, buffer_ + sizeof buffer_);
    return true;
  }
  int fd_;
  char buffer_[1 << 16];
};

}  // namespace

int eval_command(const EvalOptions& options) {
  std::unique_ptr<Loaded> loaded;
  Checkpoint checkpoint;
  std::unique_ptr<std::streambuf> trace_file;
  std::ostream trace(nullptr);  // on trace_file once it is open
  const bool tracing = !options.trace.empty();
  std::optional<RunLock> lock;
  FigureFormat format = FigureFormat::svg;
  try {
    if (options.episodes < 1) throw InputError({"--episodes", 0, 0}, "must be at least 1");
    if (options.episode && options.render.empty())
      throw InputError({"--episode", 0, 0}, "chooses the episode --render draws; give --render FILE.svg too");
    if (options.frame && options.render.empty())
      throw InputError({"--frame", 0, 0},
                       "chooses the step --render draws as a still; give --render FILE too");
    if (options.filmstrip && options.render.empty())
      throw InputError({"--filmstrip", 0, 0}, "lays out the episode --render draws; give --render FILE too");
    if (options.frame && options.filmstrip)
      throw InputError({"--filmstrip", 0, 0}, "and --frame exclude each other: a filmstrip shows " +
                                                  std::string("several steps, --frame one"));
    if (options.filmstrip &&
        (*options.filmstrip < 2 || *options.filmstrip > static_cast<std::int64_t>(max_filmstrip_frames)))
      throw InputError({"--filmstrip", 0, 0}, "must be in [2, " + std::to_string(max_filmstrip_frames) +
                                                  "] (--frame K draws one step)");
    if (!options.render.empty()) format = figure_format(options.render, "--render", true);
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
    loaded = load_run_experiment(source.run_directory, {"run.threads=1", "run.lanes=1"}, Links::follow);
    if (checkpoint.manifest_fingerprint != manifest_fingerprint(loaded->manifest))
      throw InputError({source.checkpoint.string(), 0, 0},
                       "the checkpoint does not belong to the experiment of " +
                           (source.run_directory / "manifest.toml").string());
    if (const auto n = loaded->experiment->algorithm().parameters().size(); checkpoint.parameters.size() != n)
      throw InputError({source.checkpoint.string(), 0, 0},
                       "the checkpoint has " + std::to_string(checkpoint.parameters.size()) +
                           " parameters; the experiment of " +
                           (source.run_directory / "manifest.toml").string() + " has " + std::to_string(n));
    if (!options.trace.empty()) {
      if (lock) {
        // In the run directory: never through a link, nor into a FIFO or device.
        const int fd = open_regular_file(options.trace, O_WRONLY | O_CREAT | O_TRUNC, Links::refuse);
        if (fd < 0)
          throw InputError({"--trace", 0, 0}, "cannot write " + options.trace + ": " + std::strerror(errno));
        trace_file = std::make_unique<DescriptorBuffer>(fd);
      } else {
        auto file = std::make_unique<std::filebuf>();
        if (!file->open(options.trace, std::ios::out | std::ios::binary | std::ios::trunc))
          throw InputError({"--trace", 0, 0}, "cannot write " + options.trace);
        trace_file = std::move(file);
      }
      trace.rdbuf(trace_file.get());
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
    if (tracing) {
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
        if (tracing) {
          trace << episode << "," << t;
          for (Eigen::Index i = 0; i < no; ++i) trace << "," << format_real(observation(i, 0));
          for (Eigen::Index i = 0; i < na; ++i) trace << "," << format_real(action(i, 0));
        }
        const std::uint8_t active = 1;
        double reward = 0;
        std::uint8_t done = 0;
        env.step(action.data(), &active, &env_rng, observation.data(), &reward, &done);
        terminal = done != 0;
        if (tracing) trace << "," << format_real(reward) << "," << (terminal ? 1 : 0) << "\n";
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
    if (tracing) {
      trace.flush();
      if (!trace) throw std::runtime_error("cannot write " + options.trace);
    }
    std::string drawing;  // what the render line says was drawn
    if (rendered >= 0) {
      recording.title = e.description() + ", episode " + std::to_string(rendered) + " (" +
                        (options.stochastic ? "stochastic" : "deterministic") + ")";
      // Known only now: the episode's length bounds --frame and --filmstrip.
      const auto recorded = static_cast<std::int64_t>(recording.returns.size());
      const std::string length =
          "episode " + std::to_string(rendered) + " has " + count(recorded - 1, "step");
      std::string svg;
      if (options.frame) {
        const std::int64_t k = *options.frame;
        if (k >= recorded || k < -recorded)
          throw InputError({"--frame", 0, 0}, "must be in [0, " + std::to_string(recorded - 1) +
                                                  "], or in [-" + std::to_string(recorded) +
                                                  ", -1] from the end: " + length);
        const auto step = static_cast<std::size_t>(k >= 0 ? k : recorded + k);
        svg = still_svg(recording, step);
        drawing = "a still of step " + std::to_string(step);
      } else if (options.filmstrip) {
        if (*options.filmstrip > recorded)
          throw InputError({"--filmstrip", 0, 0},
                           "must be at most " + std::to_string(recorded) +
                               ", the states after reset and after each step: " + length);
        const auto n = static_cast<std::size_t>(*options.filmstrip);
        svg = filmstrip_svg(recording, n);
        drawing = "a filmstrip of steps";
        for (std::size_t s : filmstrip_steps(recording.returns.size(), n))
          (drawing += ' ') += std::to_string(s);  // not " " + ...: GCC 12's -Wrestrict misfires on it
      } else if (format == FigureFormat::png) {
        svg = still_svg(recording, 0);
        drawing = "a still of step 0 (a PNG does not play: --frame K or --filmstrip N draw others)";
      } else {
        svg = animated_svg(recording);
        drawing = "an animation of " + count(recorded - 1, "step");
      }
      write_figure(options.render, format, svg);
    }
    const MeanInterval m = mean_interval(returns);
    const MeanInterval d = mean_interval(discounted);
    std::printf("%s after %s (%s), %s policy, seed %llu\n", e.description().c_str(),
                count(checkpoint.measured_iterations, "iteration").c_str(), options.source.c_str(),
                options.stochastic ? "stochastic" : "deterministic", static_cast<unsigned long long>(seed));
    std::printf("episodes %zu, steps %zu, ended by the task %zu\n", m.n, steps, terminated);
    if (m.n >= 2)
      std::printf("mean return %.6g, 95%% CI [%.6g, %.6g] (Student t, %s)\n", m.mean, m.mean - m.half_width,
                  m.mean + m.half_width, count(m.n, "episode").c_str());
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
      std::printf("render: %s (episode %lld, %s; %s)\n", options.render.c_str(),
                  static_cast<long long>(rendered),
                  recording.scenes.empty() ? "observations against time; the task does not draw itself"
                                           : "the task's drawing",
                  drawing.c_str());
    return exit_success;
  } catch (const InputError&) {
    std::fflush(stdout);
    return report_error(std::current_exception());
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::cerr << "pois: evaluation failed: " << e.what() << "\n";
    return exit_failure;
  }
}

}  // namespace pois::app
