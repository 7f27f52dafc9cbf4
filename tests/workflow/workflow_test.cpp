// The experiment workflow as a user drives it through `pois`: resume equivalence,
// interruption by signal, eval reproducibility, sweep aggregation, plots, bad input.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "checkpoint/checkpoint.hpp"
#include "run/progress_table.hpp"
#include "workflow_support.hpp"

namespace {

using namespace workflow;
// The executable (a declaration here hides namespace pois for unqualified use).
const std::string& pois = workflow::pois;

TEST_F(Workflow, RunDirectoryHoldsEventsAndCheckpoints) {
  const fs::path d = small_run("run", 5);
  const auto events = lines(slurp(d / "events.jsonl"));
  ASSERT_FALSE(events.empty());
  for (const auto& e : events) {
    EXPECT_EQ(e.front(), '{') << e;
    EXPECT_EQ(e.back(), '}') << e;
    EXPECT_NE(e.find("\"kind\": "), std::string::npos) << e;
  }
  EXPECT_NE(events.back().find("\"kind\": \"complete\""), std::string::npos) << events.back();
  // Every 2 iterations, and the final one (its last batch measured, not updated).
  EXPECT_TRUE(fs::exists(pois::checkpoint_path(d, 2)));
  EXPECT_TRUE(fs::exists(pois::checkpoint_path(d, 4)));
  const pois::Checkpoint last = pois::read_checkpoint(pois::latest_checkpoint(d));
  EXPECT_EQ(last.measured_iterations, 5u);
  EXPECT_EQ(last.iteration, 4u);
  EXPECT_EQ(last.rng_seed, 1u);
  EXPECT_EQ(last.episodes, 4u * 12u);
  const auto header = cells(lines(slurp(d / "progress.csv"))[0]);
  const std::vector<std::string> first = {"iteration",  "episodes",   "timesteps",  "return_mean",
                                          "return_std", "return_min", "return_max", "wall_s"};
  ASSERT_GE(header.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(header[i], first[i]);
}

TEST_F(Workflow, ResumedRunEqualsUninterruptedRun) {
  const fs::path whole = small_run("whole", 7);
  // Stopped at 3 (a complete run: its final checkpoint) and continued to 7.
  const fs::path part = small_run("part", 3);
  Result r = run({"resume", part.string(), "--quiet", "--set", "run.iterations=7"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(progress_without_timing(part), progress_without_timing(whole));
  EXPECT_EQ(lines(slurp(part / "progress.csv")).size(), 8u);
  EXPECT_NE(slurp(part / "events.jsonl").find("\"kind\": \"resumed\""), std::string::npos);
  // The resumed manifest records the new length; a second resume has nothing to do.
  EXPECT_NE(slurp(part / "manifest.toml").find("iterations = 7"), std::string::npos);
  r = run({"resume", part.string(), "--quiet"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("already has 7 iterations"), std::string::npos) << r.err;
}

// The announcement counts progress.csv's rows (a finished 3-iteration run: 3, though its
// checkpoint has 2 updates) and comes only once the resume is accepted.
TEST_F(Workflow, ResumeAnnouncesTheRowsItKeepsAndARefusalAnnouncesNothing) {
  const fs::path part = small_run("part", 3);
  Result r = run({"resume", part.string()});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("already has 3 iterations"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("resuming"), std::string::npos) << r.out;
  r = run({"resume", part.string(), "--set", "run.iterations=4"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("resuming " + part.string() + " after iteration 3\n", 0), 0u) << r.out;
}

TEST_F(Workflow, ActionBasedResumeEqualsUninterruptedRun) {
  const fs::path whole = small_run("whole", 5, apois_manifest);
  const fs::path part = small_run("part", 2, apois_manifest);
  Result r = run({"resume", part.string(), "--quiet", "--set", "run.iterations=5"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(progress_without_timing(part), progress_without_timing(whole));
}

// The baselines keep state across batches (Adam's moments, the critic's fit, PPO's Adam
// and its shuffles' iteration counter): a resumed run restores it from the checkpoint.
TEST_F(Workflow, BaselinesResumeEqualsUninterruptedRun) {
  for (const std::string name : {"reinforce", "pgpe", "trpo", "ppo"}) {
    SCOPED_TRACE(name);
    const std::string manifest =
        std::string(POIS_MANIFEST_DIR) + "/baselines/cartpole-classic-" + name + ".toml";
    const fs::path whole = small_run(name + "-whole", 5, manifest);
    const fs::path part = small_run(name + "-part", 2, manifest);
    const pois::Checkpoint c = pois::read_checkpoint(pois::latest_checkpoint(part));
    EXPECT_GT(c.algorithm_state.size(), 0) << "nothing to restore: the test would prove nothing";
    Result r = run({"resume", part.string(), "--quiet", "--set", "run.iterations=5"});
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(progress_without_timing(part), progress_without_timing(whole));
  }
}

// A run written before algorithms were plugins has progress.csv's common columns only
// (no ppo clip_fraction or approx_kl): it resumes, and goes on without them.
TEST_F(Workflow, ARunOfCommonColumnsOnlyResumesWithoutTheAlgorithmsOwn) {
  const std::string manifest = std::string(POIS_MANIFEST_DIR) + "/baselines/cartpole-classic-ppo.toml";
  const fs::path whole = small_run("whole", 5, manifest);
  const fs::path part = small_run("part", 2, manifest);
  const std::vector<std::string> header = cells(lines(slurp(part / "progress.csv"))[0]);
  const std::size_t common = pois::progress_columns().size();
  // sigma_min, sigma_median, sigma_max; clipped_objective, clipped_objective_start, clip_fraction,
  // approx_kl
  ASSERT_EQ(header.size(), common + 7);
  EXPECT_EQ(header[common], "sigma_min");
  EXPECT_EQ(header.back(), "approx_kl");
  // Keep the common cells of every line, as the file was written before.
  std::string older;
  for (const auto& line : lines(slurp(part / "progress.csv"))) {
    std::size_t cut = 0;
    for (std::size_t k = 0; k < common; ++k) cut = line.find(',', cut) + 1;
    older += line.substr(0, cut - 1) + "\n";
  }
  std::ofstream(part / "progress.csv", std::ios::trunc) << older;
  Result r = run({"resume", part.string(), "--quiet", "--set", "run.iterations=5"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto resumed = lines(slurp(part / "progress.csv"));
  ASSERT_EQ(resumed.size(), 6u);
  for (const auto& line : resumed) EXPECT_EQ(cells(line).size(), common) << line;
  // What the resumed rows leave out is the algorithm's own: the common columns, empty for
  // PPO's bound, are compared below.
  // The common columns are those of the uninterrupted run.
  const auto expected = lines(slurp(whole / "progress.csv"));
  for (std::size_t i = 1; i < resumed.size(); ++i) {
    const auto got = cells(resumed[i]), want = cells(expected[i]);
    for (std::size_t c = 0; c < common; ++c) {
      if (header[c] == "wall_s" || header[c] == "sample_s" || header[c] == "optimize_s") continue;
      EXPECT_EQ(got[c], want[c]) << header[c] << " in row " << i;
    }
  }
}

TEST_F(Workflow, InterruptCheckpointsAndResumes) {
  const fs::path d = dir_ / "interrupted";
  std::vector<std::string> args = {pois,
                                   "run",
                                   ppois_manifest,
                                   "--out",
                                   d.string(),
                                   "--set",
                                   "run.iterations=100000",
                                   "--set",
                                   "run.episodes=20",
                                   "--set",
                                   "run.horizon=200",
                                   "--set",
                                   "run.threads=1",
                                   "--set",
                                   "run.checkpoint_every=0"};
  const pid_t pid = spawn(args, dir_ / "child.out", dir_ / "child.err");
  // Wait for two rows, then Ctrl-C.
  for (int i = 0; i < 600 && lines(slurp(d / "progress.csv")).size() < 3; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_GE(lines(slurp(d / "progress.csv")).size(), 3u) << "the run did not start";
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  const std::string out = slurp(dir_ / "child.out");
  EXPECT_NE(out.find("continue with: pois resume " + d.string()), std::string::npos) << out;
  EXPECT_NE(slurp(d / "summary.json").find("\"status\": \"interrupted\""), std::string::npos);
  EXPECT_NE(slurp(d / "events.jsonl").find("\"kind\": \"interrupted\""), std::string::npos);

  const std::size_t k = lines(slurp(d / "progress.csv")).size() - 1;
  const fs::path latest = pois::latest_checkpoint(d);
  ASSERT_FALSE(latest.empty());
  const pois::Checkpoint c = pois::read_checkpoint(latest);
  EXPECT_EQ(c.iteration, k);
  EXPECT_EQ(c.measured_iterations, k);

  const std::string n = std::to_string(k + 3);
  Result r = run({"resume", d.string(), "--quiet", "--set", "run.iterations=" + n});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  r = run({"run", ppois_manifest, "--out", (dir_ / "whole").string(), "--quiet", "--set",
           "run.iterations=" + n, "--set", "run.episodes=20", "--set", "run.horizon=200", "--set",
           "run.threads=1"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(progress_without_timing(d), progress_without_timing(dir_ / "whole"));
}

TEST_F(Workflow, KilledRunResumesFromItsLastWholeCheckpoint) {
  const fs::path d = dir_ / "killed";
  const std::vector<std::string> shape = {"--set",           "run.episodes=20", "--set",
                                          "run.horizon=200", "--set",           "run.threads=1"};
  std::vector<std::string> args = {pois,
                                   "run",
                                   ppois_manifest,
                                   "--out",
                                   d.string(),
                                   "--set",
                                   "run.iterations=100000",
                                   "--set",
                                   "run.checkpoint_every=1"};
  args.insert(args.end(), shape.begin(), shape.end());
  const pid_t pid = spawn(args, dir_ / "child.out", dir_ / "child.err");
  for (int i = 0; i < 600 && lines(slurp(d / "progress.csv")).size() < 5; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGKILL);  // no chance to save anything: whatever is on disk must do
  ::waitpid(pid, nullptr, 0);
  const pois::Checkpoint c = pois::read_checkpoint(pois::latest_checkpoint(d));
  ASSERT_GE(c.iteration, 3u);
  const std::string n = "run.iterations=" + std::to_string(c.iteration + 3);
  Result r = run({"resume", d.string(), "--quiet", "--set", n});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::vector<std::string> whole = {"run",     ppois_manifest, "--out", (dir_ / "whole").string(),
                                    "--quiet", "--set",        n};
  r = run(whole, shape);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(progress_without_timing(d), progress_without_timing(dir_ / "whole"));
}

TEST_F(Workflow, ResumeRefusesBadInput) {
  Result r = run({"resume", dir_.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a run directory"), std::string::npos) << r.err;

  const fs::path d = small_run("run", 3);
  r = run({"resume", d.string(), "--set", "algorithm.delta=0.9"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("resume changes only run.iterations"), std::string::npos) << r.err;

  // A corrupted last checkpoint is refused, never loaded.
  const fs::path latest = pois::latest_checkpoint(d);
  std::string text = slurp(latest);
  text[text.find("parameters")] = 'P';
  std::ofstream(latest, std::ios::binary) << text;
  r = run({"resume", d.string(), "--set", "run.iterations=5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("checksum does not match"), std::string::npos) << r.err;
  EXPECT_EQ(lines(slurp(d / "progress.csv")).size(), 4u) << "the run must not have been touched";

  // So is one of another format version, by name.
  std::string future = slurp(latest);
  future.replace(0, std::string("pois-checkpoint 1").size(), "pois-checkpoint 2");
  std::ofstream(latest, std::ios::binary) << future;
  r = run({"resume", d.string(), "--set", "run.iterations=5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("format version 2 is not supported"), std::string::npos) << r.err;
  r = run({"eval", latest.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("format version 2 is not supported"), std::string::npos) << r.err;

  // A checkpoint of another experiment is refused.
  const fs::path other = small_run("other", 3);
  std::string manifest = slurp(other / "manifest.toml");
  manifest.replace(manifest.find("delta = 0.4"), 11, "delta = 0.5");
  std::ofstream(other / "manifest.toml", std::ios::binary) << manifest;
  r = run({"resume", other.string(), "--set", "run.iterations=5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("different experiment"), std::string::npos) << r.err;
}

TEST_F(Workflow, EvalIsReproducibleWithASeedAndTraces) {
  const fs::path d = small_run("run", 3);
  Result a = run({"eval", d.string(), "--episodes", "6", "--seed", "7"});
  ASSERT_EQ(a.code, 0) << a.out << a.err;
  EXPECT_NE(a.out.find("95% CI"), std::string::npos) << a.out;
  Result b = run({"eval", pois::latest_checkpoint(d).string(), "--episodes", "6", "--seed", "7"});
  ASSERT_EQ(b.code, 0) << b.err;
  auto mean_line = [](const std::string& out) { return out.substr(out.find("mean return")); };
  EXPECT_EQ(mean_line(a.out), mean_line(b.out));
  Result c = run({"eval", d.string(), "--episodes", "6", "--seed", "8"});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(mean_line(a.out), mean_line(c.out));

  const fs::path trace = dir_ / "trace.csv";
  Result t = run({"eval", d.string(), "--episodes", "2", "--seed", "7", "--trace", trace.string()});
  ASSERT_EQ(t.code, 0) << t.err;
  const auto rows = lines(slurp(trace));
  ASSERT_GE(rows.size(), 3u);
  EXPECT_EQ(rows[0],
            "episode,t,observation_0,observation_1,observation_2,observation_3,action_0,reward,terminal");
  const std::string steps = t.out.substr(t.out.find("steps ") + 6);
  EXPECT_EQ(rows.size() - 1, std::stoul(steps));
  double sum = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto c8 = cells(rows[i]);
    ASSERT_EQ(c8.size(), 9u) << rows[i];
    sum += std::stod(c8[7]);
  }
  // The printed mean return is the trace's total reward over its 2 episodes.
  const std::string m = t.out.substr(t.out.find("mean return ") + 12);
  EXPECT_NEAR(std::stod(m), sum / 2, 1e-4 * std::fabs(sum));

  Result stochastic = run({"eval", d.string(), "--episodes", "6", "--seed", "7", "--stochastic"});
  ASSERT_EQ(stochastic.code, 0);
  EXPECT_NE(mean_line(stochastic.out), mean_line(a.out));

  Result bad = run({"eval", d.string(), "--trace", (dir_ / "no-such-dir" / "trace.csv").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("cannot write"), std::string::npos) << bad.err;
  bad = run({"eval", d.string(), "--episodes", "0"});
  EXPECT_EQ(bad.code, 2);
  bad = run({"eval", dir_.string()});
  EXPECT_EQ(bad.code, 2);
}

TEST_F(Workflow, ActionBasedEvalUsesTheMeanActionOrSamples) {
  const fs::path d = small_run("run", 2, apois_manifest);
  Result a = run({"eval", d.string(), "--episodes", "4", "--seed", "3"});
  Result b = run({"eval", d.string(), "--episodes", "4", "--seed", "3", "--stochastic"});
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_NE(a.out.find("deterministic"), std::string::npos);
  EXPECT_NE(b.out.find("stochastic"), std::string::npos);
}

TEST_F(Workflow, SweepAggregatesSeedsWithStudentT) {
  const fs::path out = dir_ / "sweep";
  Result r = run({"sweep", ppois_manifest, "--seeds", "3", "--jobs", "2", "--out", out.string(), "--set",
                  "run.iterations=3", "--set", "run.episodes=12", "--set", "run.horizon=60"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto agg = lines(slurp(out / "aggregate.csv"));
  ASSERT_EQ(agg.size(), 4u);
  EXPECT_EQ(agg[0], "iteration,seeds,episodes,timesteps,return_mean,return_sd,return_ci_low,return_ci_high");
  std::vector<std::vector<double>> returns(3);
  for (int s = 1; s <= 3; ++s) {
    const auto rows = lines(slurp(out / ("seed-" + std::to_string(s)) / "progress.csv"));
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_NE(
        slurp(out / ("seed-" + std::to_string(s)) / "manifest.toml").find("seed = " + std::to_string(s)),
        std::string::npos);
    for (std::size_t i = 1; i < rows.size(); ++i) returns[i - 1].push_back(std::stod(cells(rows[i])[3]));
  }
  const double t975_2 = 4.302652729911275;  // Student t, 2 degrees of freedom
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& v = returns[i];
    const double mean = (v[0] + v[1] + v[2]) / 3;
    const double sd = std::sqrt(
        ((v[0] - mean) * (v[0] - mean) + (v[1] - mean) * (v[1] - mean) + (v[2] - mean) * (v[2] - mean)) / 2);
    const auto c = cells(agg[i + 1]);
    EXPECT_EQ(std::stoi(c[0]), static_cast<int>(i + 1));
    EXPECT_EQ(c[1], "3");
    EXPECT_EQ(std::stod(c[2]), 12.0 * static_cast<double>(i + 1));
    EXPECT_NEAR(std::stod(c[4]), mean, 1e-8 * std::fabs(mean));
    EXPECT_NEAR(std::stod(c[5]), sd, 1e-8 * sd);
    EXPECT_NEAR(std::stod(c[6]), mean - t975_2 * sd / std::sqrt(3.0), 1e-7 * std::fabs(mean));
    EXPECT_NEAR(std::stod(c[7]), mean + t975_2 * sd / std::sqrt(3.0), 1e-7 * std::fabs(mean));
  }
  // The sweep plots as one series with its seed count.
  const fs::path svg = dir_ / "sweep.svg";
  r = run({"plot", out.string(), "-o", svg.string(), "--no-png"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(svg).find(">sweep (3 seeds)</text>"), std::string::npos);

  // Running it again keeps the complete seeds.
  r = run({"sweep", ppois_manifest, "--seeds", "3", "--out", out.string(), "--set", "run.iterations=3",
           "--set", "run.episodes=12", "--set", "run.horizon=60"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("seed 2: already complete"), std::string::npos) << r.out;

  r = run({"sweep", ppois_manifest, "--seeds", "0", "--out", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--seeds: must be at least 1"), std::string::npos) << r.err;
}

TEST_F(Workflow, InterruptedSweepContinuesToTheSameAggregate) {
  const fs::path out = dir_ / "sweep";
  const std::vector<std::string> shape = {"--set",           "run.episodes=20", "--set",
                                          "run.horizon=200", "--set",           "run.checkpoint_every=0"};
  std::vector<std::string> args = {
      pois,         "sweep", ppois_manifest,         "--seeds", "2", "--jobs", "2", "--out",
      out.string(), "--set", "run.iterations=100000"};
  args.insert(args.end(), shape.begin(), shape.end());
  const pid_t pid = spawn(args, dir_ / "sweep.out", dir_ / "sweep.err");
  auto rows = [&](int seed) {
    return lines(slurp(out / ("seed-" + std::to_string(seed)) / "progress.csv")).size();
  };
  for (int i = 0; i < 600 && (rows(1) < 3 || rows(2) < 3); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_GE(rows(1), 3u);
  ASSERT_GE(rows(2), 3u);
  // Only the sweep process gets the signal; it passes the stop on to its children.
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT) << slurp(dir_ / "sweep.out");
  EXPECT_NE(slurp(dir_ / "sweep.out").find("sweep interrupted"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "aggregate.csv"));
  std::size_t most = 0;
  for (int s = 1; s <= 2; ++s) {
    const fs::path seed = out / ("seed-" + std::to_string(s));
    EXPECT_NE(slurp(seed / "summary.json").find("\"status\": \"interrupted\""), std::string::npos);
    ASSERT_FALSE(pois::latest_checkpoint(seed).empty());
    most = std::max(most, rows(s) - 1);
  }

  const std::string n = "run.iterations=" + std::to_string(most + 2);
  Result r = run({"sweep", ppois_manifest, "--seeds", "2", "--out", out.string(), "--set", n}, shape);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("seed 1: resumed"), std::string::npos) << r.out;
  const fs::path fresh = dir_ / "fresh";
  r = run({"sweep", ppois_manifest, "--seeds", "2", "--out", fresh.string(), "--set", n}, shape);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(slurp(out / "aggregate.csv"), slurp(fresh / "aggregate.csv"));
  for (int s = 1; s <= 2; ++s)
    EXPECT_EQ(progress_without_timing(out / ("seed-" + std::to_string(s))),
              progress_without_timing(fresh / ("seed-" + std::to_string(s))));
}

TEST_F(Workflow, PlotDrawsOneSeriesPerInput) {
  const fs::path a = small_run("p-pois", 3);
  const fs::path b = small_run("a-pois", 3, apois_manifest);
  const fs::path svg = dir_ / "figure.svg";
  Result r = run({"plot", a.string(), b.string(), "-o", svg.string(), "--no-png"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::map<std::string, int> classes;
  EXPECT_EQ(check_xml(slurp(svg), classes), "svg");
  EXPECT_EQ(classes["series"], 2);
  EXPECT_EQ(classes["mean"], 2);
  EXPECT_EQ(classes["band"], 2);
  EXPECT_NE(slurp(svg).find(">trajectories</text>"), std::string::npos);
  EXPECT_NE(slurp(svg).find(">a-pois</text>"), std::string::npos);

  r = run({"plot", a.string(), "-o", svg.string(), "--x", "iterations", "--no-png", "--label", "mine"});
  ASSERT_EQ(r.code, 0) << r.err;
  classes.clear();
  EXPECT_EQ(check_xml(slurp(svg), classes), "svg");
  EXPECT_EQ(classes["series"], 1);
  EXPECT_NE(slurp(svg).find(">mine</text>"), std::string::npos);

  r = run({"plot", dir_.string(), "-o", svg.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("neither a run directory"), std::string::npos) << r.err;
  r = run({"plot", a.string(), "-o", (dir_ / "figure.pdf").string()});
  EXPECT_EQ(r.code, 2);
}

}  // namespace

// Issue 27, item 9: the deviations of the distribution that collected each batch are
// progress.csv columns, and their collapse below run.collapse_warning is said once, in
// events.jsonl and on the console.
TEST_F(Workflow, DeviationsAreColumnsAndTheirCollapseIsSaidOnce) {
  const fs::path d = dir_ / "collapse";
  Result r = run({"run", ppois_manifest, "--out", d.string(), "--set", "run.iterations=3", "--set",
                  "run.episodes=10", "--set", "run.threads=1", "--set", "run.collapse_warning=2"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto rows = lines(slurp(d / "progress.csv"));
  const auto header = cells(rows[0]);
  const auto at = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_LT(at("sigma_max"), header.size());
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto row = cells(rows[i]);
    const double lo = std::stod(row[at("sigma_min")]), mid = std::stod(row[at("sigma_median")]),
                 hi = std::stod(row[at("sigma_max")]);
    EXPECT_TRUE(lo > 0 && lo <= mid && mid <= hi) << rows[i];
  }
  // The hyperpolicy starts at sigma 1 (below 2): said at the first iteration, and only then.
  EXPECT_EQ(std::stod(cells(rows[1])[at("sigma_max")]), 1.0);
  const std::string events = slurp(d / "events.jsonl");
  std::size_t said = 0;
  for (const auto& e : lines(events)) said += e.find("\"kind\": \"collapse\"") != std::string::npos;
  EXPECT_EQ(said, 1u) << events;
  EXPECT_NE(r.out.find("warning: every deviation of the hyperpolicy is below 2"), std::string::npos) << r.out;

  // Off with 0, and never said while the deviations stay above the threshold.
  const fs::path quiet = dir_ / "no-collapse";
  r = run({"run", ppois_manifest, "--out", quiet.string(), "--set", "run.iterations=2", "--set",
           "run.episodes=10", "--set", "run.threads=1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(quiet / "events.jsonl").find("collapse"), std::string::npos);
}
