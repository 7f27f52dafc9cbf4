// The campaign module (framework/campaign/) under the faults of issue 28, items 1 and 4:
// sweeps and studies that would mix experiments, runs inside a campaign's directory, and a
// study killed with SIGKILL. Also the readers it decides with (run/run_record.hpp).
#include <signal.h>

#include "campaign/cost.hpp"
#include "campaign/cost_model.hpp"
#include "campaign/run_state.hpp"
#include "run/run_record.hpp"
#include "workflow_support.hpp"

namespace workflow {

namespace {

const std::vector<std::string> q = {"--set", "run.episodes=10", "--set", "run.horizon=50"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

bool alive(long pid) {
  return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

// The pid a run directory's lock names (0: none).
long lock_pid(const fs::path& run) {
  return pois::lock_holder(run, false).pid;
}

// A two-curve study of the classic cart-pole, `iterations` each; `extra` is appended to
// [study], `figure` to its [[figure]].
fs::path write_study(const fs::path& dir, int iterations, int seeds = 2, const std::string& extra = "",
                     const std::string& figure = "") {
  const fs::path file = dir / "study.toml.in";
  std::ofstream(file) << "[study]\nseeds = " << seeds << "\niterations = " << iterations
                      << "\nset = [\"run.episodes=10\", \"run.horizon=50\", \"run.threads=1\"]\n"
                      << extra << "\n[[figure]]\nname = \"cartpole\"\n"
                      << figure << "  [[figure.curve]]\n  label = \"P-POIS\"\n  manifest = \""
                      << ppois_manifest << "\"\n"
                      << "  [[figure.curve]]\n  label = \"A-POIS\"\n  manifest = \"" << apois_manifest
                      << "\"\n";
  return file;
}

}  // namespace

class Campaign : public Workflow {};

// Issue 28, 1: a second sweep of another manifest into the same directory kept seeds 1 and
// 2 of the first and averaged them with its own seed 3.
TEST_F(Campaign, SweepRefusesKeptSeedsOfAnotherManifest) {
  const std::string s = (dir_ / "S").string();
  Result r = run(with({"sweep", ppois_manifest, "--seeds", "2", "--out", s, "--set", "run.iterations=3"}, q));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const std::string before = slurp(dir_ / "S" / "aggregate.csv");
  r = run(with({"sweep", apois_manifest, "--seeds", "3", "--out", s, "--set", "run.iterations=3"}, q));
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("seed 1 ("), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("another experiment"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a-pois"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "S" / "seed-3")) << "refused before anything ran";
  EXPECT_EQ(slurp(dir_ / "S" / "aggregate.csv"), before);
}

// Issue 28, 1: a rerun with other --set values (episodes 20, horizon 100) kept the old seeds.
TEST_F(Campaign, SweepRefusesKeptSeedsOfOtherSetValues) {
  const std::string s = (dir_ / "S").string();
  ASSERT_EQ(
      run(with({"sweep", ppois_manifest, "--seeds", "2", "--out", s, "--set", "run.iterations=3"}, q)).code,
      0);
  const Result r = run({"sweep", ppois_manifest, "--seeds", "2", "--out", s, "--set", "run.iterations=3",
                        "--set", "run.episodes=20", "--set", "run.horizon=100"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("seed 1 ("), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("episodes = 10' in the run, 'episodes = 20' in the plan"), std::string::npos) << r.err;
  // What does not change the numbers may change: more iterations and other threads extend it.
  const Result longer = run(with({"sweep", ppois_manifest, "--seeds", "3", "--out", s, "--set",
                                  "run.iterations=4", "--set", "run.threads=2"},
                                 q));
  EXPECT_EQ(longer.code, 0) << longer.out << longer.err;
  EXPECT_EQ(lines(slurp(dir_ / "S" / "aggregate.csv")).size(), 5u);
}

// Issue 28, 1: a sweep into a study's curve was accepted, even while the study ran, and a
// study rerun then kept its foreign seed in the curve's row of final.csv.
TEST_F(Campaign, NoSweepInsideAStudyAndNoForeignSeedKeptByAStudy) {
  const fs::path st = dir_ / "ST";
  Result r = run({"study", write_study(dir_, 3).string(), "--out", st.string(), "--no-png"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  r = run(with({"sweep", apois_manifest, "--seeds", "4", "--out", (st / "cartpole" / "p-pois").string(),
                "--set", "run.iterations=3"},
               q));
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("inside the study directory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(st / "cartpole" / "p-pois" / "seed-3"));

  // A seed of another algorithm put there by hand (--force) is found when the study grows to it.
  r = run(with({"run", apois_manifest, "--out", (st / "cartpole" / "p-pois" / "seed-3").string(), "--force",
                "--quiet", "--set", "run.iterations=3", "--set", "run.seed=3"},
               q));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const std::string final_before = slurp(st / "final.csv");
  r = run({"study", write_study(dir_, 3).string(), "--out", st.string(), "--seeds", "3", "--no-png"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("cartpole/p-pois seed 3 ("), std::string::npos) << r.err;
  EXPECT_EQ(slurp(st / "final.csv"), final_before);
}

// Issue 28, 1: a single run inside a sweep's or a study's directory needs --force.
TEST_F(Campaign, RunInsideASweepOrStudyNeedsForce) {
  const std::string s = (dir_ / "S").string();
  ASSERT_EQ(
      run(with({"sweep", ppois_manifest, "--seeds", "1", "--out", s, "--set", "run.iterations=2"}, q)).code,
      0);
  Result r =
      run(with({"run", ppois_manifest, "--out", s + "/seed-7", "--quiet", "--set", "run.iterations=2"}, q));
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("inside the sweep directory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "S" / "seed-7"));
  r = run(with(
      {"run", ppois_manifest, "--out", s + "/seed-7", "--quiet", "--force", "--set", "run.iterations=2"}, q));
  EXPECT_EQ(r.code, 0) << r.out << r.err;

  const fs::path st = dir_ / "ST";
  ASSERT_EQ(run({"study", write_study(dir_, 2, 1).string(), "--out", st.string(), "--no-png"}).code, 0);
  r = run(with({"run", ppois_manifest, "--out", (st / "cartpole" / "x").string(), "--quiet"}, q));
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("inside the study directory"), std::string::npos) << r.err;
}

// Issue 28, 4: a SIGKILLed study left its children running (parent pid 1); a rerun then
// failed ("seed 1: failed with exit code 2") on the orphans' locks, and the refused child
// truncated the orphan's pois.log.
TEST_F(Campaign, KilledStudyTakesItsChildrenWithIt) {
  const fs::path st = dir_ / "ST";
  const fs::path file = write_study(dir_, 100000);
  const pid_t study = spawn({pois, "study", file.string(), "--out", st.string(), "--jobs", "2", "--no-png"},
                            dir_ / "study.out", dir_ / "study.err");
  const fs::path a = st / "cartpole" / "p-pois" / "seed-1", b = st / "cartpole" / "a-pois" / "seed-1";
  ASSERT_TRUE(wait_until([&] { return rows(a) >= 2 && rows(b) >= 1 && lock_pid(a) && lock_pid(b); }))
      << slurp(dir_ / "study.out") << slurp(dir_ / "study.err");
  const long child_a = lock_pid(a), child_b = lock_pid(b);
  // Issue 25, 4: the progress of the running study, read from another process.
  const Result status = run({"study", "--status", st.string()});
  EXPECT_EQ(status.code, 0) << status.err;
  EXPECT_NE(status.out.find("written by pois process " + std::to_string(study) + " (study)"),
            std::string::npos)
      << status.out;
  EXPECT_NE(status.out.find("runs 0 done, 2 running, 0 failed, 2 left of 4; CPU "), std::string::npos)
      << status.out;
  ::kill(study, SIGKILL);
  EXPECT_EQ(wait_exit(study), 128 + SIGKILL);
  // Each child got SIGTERM when its parent died: it checkpoints and ends.
  EXPECT_TRUE(wait_until([&] { return !alive(child_a) && !alive(child_b); }, 30)) << "orphans still running";
  const std::string log_a = slurp(a / "pois.log");
  EXPECT_NE(log_a.find("interrupted by signal 15"), std::string::npos) << log_a;

  // The rerun resumes both (a shorter budget than the rows some already have is kept).
  const Result r = run({"study", file.string(), "--out", st.string(), "--iterations", "3", "--no-png"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  // Logs are appended to: the first child's lines are still there.
  EXPECT_EQ(slurp(a / "pois.log").rfind(log_a, 0), 0u);
}

// Issue 28, 4: a rerun names the process that holds a seed.
TEST_F(Campaign, StudyNamesTheProcessHoldingASeed) {
  const fs::path st = dir_ / "ST";
  const fs::path file = write_study(dir_, 2, 1);
  const fs::path seed = st / "cartpole" / "p-pois" / "seed-1";
  // Another process runs into the seed's directory (--force: it is inside the study).
  fs::create_directories(st / "cartpole" / "p-pois");
  const pid_t other = spawn(with({pois, "run", ppois_manifest, "--out", seed.string(), "--force", "--quiet",
                                  "--set", "run.iterations=100000", "--set", "run.seed=1"},
                                 q),
                            dir_ / "other.out", dir_ / "other.err");
  ASSERT_TRUE(wait_until([&] { return rows(seed) >= 1; }));
  const Result r = run({"study", file.string(), "--out", st.string(), "--no-png"});
  ::kill(other, SIGTERM);
  wait_exit(other);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("cartpole/p-pois seed 1: not started: " + seed.string() +
                       " is in use by pois process " + std::to_string(other) + " (run)"),
            std::string::npos)
      << r.out;
}

// The readers decide by the files' structure, not their text: a summary whose error
// message quotes a complete status is still failed, and a lock naming a pid that no
// process holds is an interrupted run (its process died without writing its summary).
TEST_F(Campaign, ReadersAndTheInterruptedState) {
  const fs::path run_dir = small_run("run", 3);
  EXPECT_EQ(pois::read_run_status(run_dir), pois::RunStatus::complete);
  EXPECT_EQ(pois::read_progress_rows(run_dir), 3u);
  EXPECT_EQ(pois::campaign::inspect_run(run_dir, 3).state, pois::campaign::RunState::complete);
  EXPECT_EQ(pois::campaign::inspect_run(run_dir, 4).state, pois::campaign::RunState::stopped);

  std::ofstream(run_dir / "summary.json") << "{\n  \"error\": \"\\\"status\\\": \\\"complete\\\"\",\n"
                                             "  \"parameters\": [1, 2],\n  \"status\": \"failed\"\n}\n";
  EXPECT_EQ(pois::read_run_status(run_dir), pois::RunStatus::failed);
  EXPECT_EQ(pois::campaign::inspect_run(run_dir, 4).state, pois::campaign::RunState::failed);

  // What a SIGKILLed run leaves: summary.json "running", its pid in pois.lock, the lock free.
  std::ofstream(run_dir / "summary.json") << "{\n  \"status\": \"running\"\n}\n";
  std::ofstream(run_dir / "pois.lock") << "999999999 run\n";
  const auto found = pois::campaign::inspect_run(run_dir, 4);
  EXPECT_EQ(found.state, pois::campaign::RunState::interrupted);
  EXPECT_EQ(found.holder.pid, 999999999);
  EXPECT_FALSE(found.holder.held);
  EXPECT_EQ(pois::campaign::decide(found), pois::campaign::Decision::resume);

  // A damaged tail ends the whole rows.
  std::string csv = slurp(run_dir / "progress.csv");
  csv.resize(csv.size() - 5);
  std::ofstream(run_dir / "progress.csv") << csv;
  EXPECT_EQ(pois::read_progress_rows(run_dir), 2u);
}

// Issue 25, 3: every study writes its statistics; a study of 2 seeds warns instead of
// printing intervals; normalised scores give aggregate-scores.csv and profiles.svg, which
// `pois plot` redraws; --status reads the directory.
TEST_F(Campaign, StudyStatisticsFilesWarningsAndStatus) {
  const fs::path st = dir_ / "ST";
  const fs::path file = write_study(dir_, 3, 2, "bootstrap_samples = 500\n", "random = 0\nreference = 500\n");
  Result r = run({"study", file.string(), "--out", st.string(), "--no-png"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("cartpole/P-POIS: intervals from 2 seeds are not meaningful"), std::string::npos)
      << r.err;
  // Not a terminal: the progress line after every run that ends, the last with all done.
  EXPECT_NE(r.out.find("\nruns 4 done, 0 running, 0 failed, 0 left of 4; CPU "), std::string::npos) << r.out;
  const auto stats = lines(slurp(st / "statistics.csv"));
  ASSERT_EQ(stats.size(), 3u);
  EXPECT_EQ(stats[0], "figure,curve,seeds,trajectories,mean,mean_lo,mean_hi,median,iqm,iqm_lo,iqm_hi");
  const auto c = cells(stats[1]);
  EXPECT_EQ(c[2], "2");
  EXPECT_TRUE(c[5].empty() && c[6].empty() && c[9].empty() && c[10].empty()) << stats[1];
  // The final value of each seed, as final.csv takes it: the mean here is final.csv's.
  EXPECT_EQ(c[4], cells(lines(slurp(st / "final.csv"))[1])[5]);
  EXPECT_EQ(lines(slurp(st / "pairs.csv"))[0],
            "figure,curve_a,curve_b,welch_t,welch_df,welch_p,probability_of_improvement,poi_lo,poi_hi");
  EXPECT_EQ(lines(slurp(st / "power.csv")).size(), 2u);
  EXPECT_EQ(lines(slurp(st / "aggregate-scores.csv")).size(), 3u);
  std::map<std::string, int> classes;
  EXPECT_EQ(check_xml(slurp(st / "profiles.svg"), classes), "svg");
  EXPECT_EQ(classes["series"], 2);

  // Three seeds: intervals, the same numbers from `pois plot` into another directory.
  r = run({"study", file.string(), "--out", st.string(), "--seeds", "3", "--no-png"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err.find("not meaningful"), std::string::npos) << r.err;
  const auto three = cells(lines(slurp(st / "statistics.csv"))[1]);
  EXPECT_FALSE(three[9].empty());
  EXPECT_LE(std::stod(three[9]), std::stod(three[8]));
  EXPECT_GE(std::stod(three[10]), std::stod(three[8]));
  r = run({"plot", st.string(), "-o", (dir_ / "figures").string(), "--no-png"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const char* f : {"statistics.csv", "pairs.csv", "power.csv", "aggregate-scores.csv", "profiles.svg"})
    EXPECT_EQ(slurp(dir_ / "figures" / f), slurp(st / f)) << f;

  r = run({"study", "--status", st.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("runs 6 done, 0 running, 0 failed, 0 left of 6; CPU "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no study process holds it"), std::string::npos) << r.out;
}

// Issue 25, must hold: a missing `random` or `reference` and a `bootstrap_samples` of 0 are
// refused at FILE:LINE:COL.
TEST_F(Campaign, StudyRefusesIncompleteNormalisationAndNoBootstrapSamples) {
  const fs::path st = dir_ / "ST";
  fs::path file = write_study(dir_, 2, 3, "bootstrap_samples = 0\n");
  Result r = run({"study", file.string(), "--out", st.string(), "--no-png"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(file.string() + ":5:21: 'bootstrap_samples' must be an integer in [1, 10000000]"),
            std::string::npos)
      << r.err;
  file = write_study(dir_, 2, 3, "", "reference = 500\n");
  r = run({"study", file.string(), "--out", st.string(), "--no-png"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(file.string() + ":6:1: figure 'cartpole' has no 'random'"), std::string::npos)
      << r.err;
  file = write_study(dir_, 2, 3, "", "random = 5\nreference = 5\n");
  r = run({"study", file.string(), "--out", st.string(), "--no-png"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(file.string() + ":9:13: 'reference' must differ from 'random'"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(st / "cartpole")) << "refused before anything ran";
}

// The cost model: a curve's CPU seconds per iteration from its runs' cost.csv over their
// rows; a curve with nothing measured at the others' rate per step times its own steps.
TEST_F(Campaign, CostModelFromCostFilesAndLongestFirst) {
  namespace c = pois::campaign;
  std::vector<c::RunGroup> groups(2);
  for (std::size_t g = 0; g < 2; ++g) {
    groups[g].name = g ? "b" : "a";
    groups[g].directory = dir_ / (g ? "b" : "a");
    groups[g].first_seed = 1;
    groups[g].seeds = 2;
    groups[g].iterations = 10;
  }
  groups[0].steps_per_iteration = 100;
  groups[1].steps_per_iteration = 400;
  // Curve a, seed 1: 4 rows for 2 + 0.5 CPU s (two processes).
  const fs::path a1 = dir_ / "a" / "seed-1";
  fs::create_directories(a1.parent_path());
  fs::copy(small_run("tmp", 4), a1, fs::copy_options::recursive);
  std::ofstream(a1 / "cost.csv") << c::cost_header << "\nrun,3,1.5,0.5,143\nresume,1,0.5,0,0\n";
  const c::Plan plan = c::seed_major(groups);
  const c::CostModel model(plan);
  EXPECT_EQ(model.measured_runs(), 1u);
  EXPECT_DOUBLE_EQ(model.spent(), 2.5);
  EXPECT_DOUBLE_EQ(model.per_iteration(0), 2.5 / 4);
  EXPECT_DOUBLE_EQ(model.per_iteration(1), 2.5 / (4 * 100) * 400);
  EXPECT_DOUBLE_EQ(model.remaining({0, 1}, 4), 2.5 / 4 * 6);
  // Longest first: b's runs (4 times the steps), then a's seed 2 (10 rows left), then seed 1.
  const c::Plan order = c::longest_first(plan, model);
  ASSERT_EQ(order.size, 4u);
  EXPECT_EQ(order.run(0).group, 1u);
  EXPECT_EQ(order.run(1).group, 1u);
  EXPECT_EQ(order.run(2).group, 0u);
  EXPECT_EQ(order.run(2).seed, 2u);
  EXPECT_EQ(order.run(3).seed, 1u);
}

}  // namespace workflow
