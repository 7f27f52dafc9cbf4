// The run directory under faults (issue 16): one writer at a time, a lock left by a
// killed process taken over, resume only from whole rows, runs whose returns go
// non-finite or whose disk fills up end "failed" and say why, sweeps hand out their seeds
// lazily and check their arithmetic, and eval names what it refuses.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "checkpoint/checkpoint.hpp"
#include "workflow_support.hpp"

namespace {

using namespace workflow;
// The executable (a declaration here hides namespace pois for unqualified use).
const std::string& pois = workflow::pois;

const std::string lqg_manifest = std::string(POIS_MANIFEST_DIR) + "/lqg-ppois.toml";
const std::string npois_deep_manifest = std::string(POIS_MANIFEST_DIR) + "/paper/cartpole-npois-deep.toml";
// Iterations of a few milliseconds, so that a long run is still at work when looked at.
const std::vector<std::string> shape = {"--set",           "run.episodes=20", "--set",
                                        "run.horizon=200", "--set",           "run.threads=1"};

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The pid a lock file records (0: none).
long lock_pid(const fs::path& run) {
  return std::strtol(slurp(run / "pois.lock").c_str(), nullptr, 10);
}

// Rows ending with a line end.
std::size_t whole_rows(const fs::path& run) {
  const std::string text = slurp(run / "progress.csv");
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n == 0 ? 0 : n - 1;
}

void replace_line(const fs::path& file, std::size_t line, const std::string& text) {
  auto l = lines(slurp(file));
  l.at(line - 1) = text;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  for (const auto& s : l) out << s << "\n";
}

class Hardening : public Workflow {
 protected:
  pid_t start(const std::vector<std::string>& args) {
    return spawn(std::vector<std::string>{pois} + args, dir_ / "child.out", dir_ / "child.err");
  }
};

TEST_F(Hardening, SecondWriterIsRefusedAtOnceNamingTheHolder) {
  // The reproducer, with a first resume that is still at work when the others come.
  const fs::path d = dir_ / "run";
  Result r = run({"run", ppois_manifest, "--out", d.string(), "--quiet", "--set", "run.iterations=3", "--set",
                  "run.checkpoint_every=1"},
                 shape);
  ASSERT_EQ(r.code, 0) << r.err;
  const pid_t holder =
      start(std::vector<std::string>{"resume", d.string(), "--quiet", "--set", "run.iterations=100000"});
  ASSERT_TRUE(wait_until([&] { return rows(d) >= 6; })) << slurp(dir_ / "child.err");
  const std::string named = "in use by pois process " + std::to_string(holder);

  r = run({"resume", d.string(), "--quiet", "--set", "run.iterations=5"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
  r = run({"run", ppois_manifest, "--out", d.string(), "--quiet", "--force"}, shape);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
  r = run({"eval", d.string(), "--episodes", "2", "--trace", (d / "trace.csv").string()});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "trace.csv"));
  // Reading is not writing: eval without a trace into the directory goes ahead.
  r = run({"eval", d.string(), "--episodes", "2"});
  EXPECT_EQ(r.code, 0) << r.err;

  ::kill(holder, SIGINT);
  ASSERT_EQ(wait_exit(holder), 128 + SIGINT) << slurp(dir_ / "child.err");
  // Consistent and resumable: rows, checkpoint, manifest and summary agree.
  const std::size_t k = rows(d);
  EXPECT_EQ(pois::read_checkpoint(pois::latest_checkpoint(d)).measured_iterations, k);
  const std::string n = std::to_string(k + 2);
  r = run({"resume", d.string(), "--quiet", "--set", "run.iterations=" + n});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const fs::path whole = dir_ / "whole";
  r = run({"run", ppois_manifest, "--out", whole.string(), "--quiet", "--set", "run.iterations=" + n}, shape);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(progress_without_timing(d), progress_without_timing(whole));
  EXPECT_NE(slurp(d / "manifest.toml").find("\niterations = " + n + "\n"), std::string::npos);
  EXPECT_NE(slurp(d / "summary.json").find("\"iterations\": " + n + ","), std::string::npos);
  EXPECT_EQ(slurp(d / "pois.lock"), "") << "a released lock records no holder";
}

TEST_F(Hardening, ALockLeftByAKilledProcessIsTakenOver) {
  const fs::path d = dir_ / "run";
  const pid_t holder =
      start(std::vector<std::string>{"run", ppois_manifest, "--out", d.string(), "--set",
                                     "run.iterations=100000", "--set", "run.checkpoint_every=1"} +
            shape);
  ASSERT_TRUE(wait_until([&] { return rows(d) >= 4; })) << slurp(dir_ / "child.err");
  ::kill(holder, SIGKILL);
  ASSERT_EQ(wait_exit(holder), 128 + SIGKILL);
  EXPECT_EQ(lock_pid(d), holder) << "the killed holder could not empty the lock file";

  const pois::Checkpoint c = pois::read_checkpoint(pois::latest_checkpoint(d));
  Result r =
      run({"resume", d.string(), "--quiet", "--set", "run.iterations=" + std::to_string(c.iteration + 2)});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const std::string events = slurp(d / "events.jsonl");
  EXPECT_NE(events.find("\"kind\": \"lock\", \"message\": \"took over the lock of pois process " +
                        std::to_string(holder) + " (run), which ended without releasing it\""),
            std::string::npos)
      << events;
  EXPECT_EQ(slurp(d / "pois.lock"), "");
}

TEST_F(Hardening, ResumeCutsADamagedTailBackToAWholeCheckpoint) {
  // small: checkpoints every 2 iterations; a finished 6-iteration run has 2, 4 and 6.
  const fs::path whole = small_run("whole", 8);
  const fs::path svg = dir_ / "figure.svg";

  // Cut 30 characters into the 5th data row: checkpoint 6 needs it, checkpoint 4 does not.
  const fs::path cut = small_run("cut", 6);
  {
    const std::string text = slurp(cut / "progress.csv");
    std::size_t at = 0;
    for (int line = 0; line < 5; ++line) at = text.find('\n', at) + 1;
    std::ofstream(cut / "progress.csv", std::ios::binary | std::ios::trunc) << text.substr(0, at + 30);
  }
  Result r = run({"resume", cut.string(), "--quiet", "--set", "run.iterations=8"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(progress_without_timing(cut), progress_without_timing(whole));
  std::string events = slurp(cut / "events.jsonl");
  EXPECT_NE(events.find("\"kind\": \"repaired\", \"message\": \"progress.csv: row 5 (line 6) is cut short"),
            std::string::npos)
      << events;
  r = run({"plot", cut.string(), "-o", svg.string(), "--no-png"});
  EXPECT_EQ(r.code, 0) << r.err;

  // A row replaced by garbage: back to the latest checkpoint before it.
  const fs::path garbage = small_run("garbage", 6);
  replace_line(garbage / "progress.csv", 4, "garbage,row,here");
  r = run({"resume", garbage.string(), "--quiet", "--set", "run.iterations=8"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(progress_without_timing(garbage), progress_without_timing(whole));
  events = slurp(garbage / "events.jsonl");
  EXPECT_NE(events.find("row 3 (line 4) is damaged (iteration is not a count: \\\"garbage\\\")"),
            std::string::npos)
      << events;
  EXPECT_NE(events.find("continued from iteration-000002.ckpt"), std::string::npos) << events;
  r = run({"plot", garbage.string(), "-o", svg.string(), "--no-png"});
  EXPECT_EQ(r.code, 0) << r.err;

  // Damage before the first checkpoint's rows leaves nothing whole to continue: refused,
  // and the directory is left as it was.
  const fs::path early = small_run("early", 6);
  replace_line(early / "progress.csv", 3, "garbage,row,here");
  const std::string before = slurp(early / "progress.csv");
  r = run({"resume", early.string(), "--quiet", "--set", "run.iterations=8"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.err.rfind((early / "progress.csv").string() + ":3:", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("the run cannot be resumed"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(early / "progress.csv"), before);
  EXPECT_EQ(pois::checkpoints(early).size(), 3u);
}

TEST_F(Hardening, ResumeChecksTheHeaderTheCountersAndTheEventLog) {
  // Not pois's header: refused before anything changes.
  const fs::path header = small_run("header", 4);
  replace_line(header / "progress.csv", 1, "iteration,episodes,return");
  Result r = run({"resume", header.string(), "--set", "run.iterations=6"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(
      r.err.rfind((header / "progress.csv").string() + ":1:1: the first line is not the progress.csv header",
                  0),
      0u)
      << r.err;

  // A row whose counters disagree with the checkpoint's: back to the checkpoint before.
  const fs::path counters = small_run("counters", 6);
  auto row = cells(lines(slurp(counters / "progress.csv")).at(4));
  row.at(1) = std::to_string(std::stoul(row.at(1)) + 1);  // row 4's episodes
  std::string edited;
  for (const auto& c : row) edited += (edited.empty() ? "" : ",") + c;
  replace_line(counters / "progress.csv", 5, edited);
  r = run({"resume", counters.string(), "--quiet", "--set", "run.iterations=8"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const std::string events = slurp(counters / "events.jsonl");
  EXPECT_NE(events.find("continued from iteration-000002.ckpt"), std::string::npos) << events;
  EXPECT_EQ(progress_without_timing(counters), progress_without_timing(small_run("whole", 8)));

  // Half a line at the end of events.jsonl (a run killed while appending) is cut; the
  // repair is printed too.
  const fs::path log = small_run("log", 4);
  std::ofstream(log / "events.jsonl", std::ios::app) << "{\"iteration\": 4, \"wall_s";
  r = run({"resume", log.string(), "--set", "run.iterations=6"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("repaired: events.jsonl: its last line was cut short; removed it"), std::string::npos)
      << r.out;
  for (const auto& e : lines(slurp(log / "events.jsonl"))) EXPECT_EQ(e.back(), '}') << e;
}

TEST_F(Hardening, NonFiniteReturnsFailTheRun) {
  const fs::path d = dir_ / "run";
  Result r = run({"run", lqg_manifest, "--out", d.string(), "--quiet", "--set", "environment.a=[100.0]",
                  "--set", "run.horizon=200", "--set", "run.iterations=3", "--set", "run.threads=1"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("iteration 1: the batch's returns are not finite"), std::string::npos) << r.err;
  const std::string summary = slurp(d / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"iterations\": 1,"), std::string::npos) << summary;
  const auto events = lines(slurp(d / "events.jsonl"));
  ASSERT_FALSE(events.empty());
  EXPECT_NE(events.back().find("\"kind\": \"failed\""), std::string::npos) << events.back();
  EXPECT_EQ(rows(d), 1u);
}

TEST_F(Hardening, InfiniteDiagnosticsAreEvents) {
  const fs::path d = dir_ / "run";
  Result r = run({"run", npois_deep_manifest, "--out", d.string(), "--quiet", "--set", "run.iterations=2",
                  "--set", "run.horizon=100", "--set", "run.threads=1"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto table = lines(slurp(d / "progress.csv"));
  const auto header = cells(table.at(0));
  const std::string events = slurp(d / "events.jsonl");
  std::size_t infinite = 0;
  for (std::size_t i = 1; i < table.size(); ++i) {
    const auto row = cells(table[i]);
    for (std::size_t c = 0; c < row.size(); ++c)
      if (row[c] == "inf" || row[c] == "-inf") {
        ++infinite;
        EXPECT_NE(events.find("{\"iteration\": " + std::to_string(i) + ", "), std::string::npos);
        EXPECT_NE(events.find(header[c] + " = " + row[c]), std::string::npos) << header[c] << "\n" << events;
      }
  }
  EXPECT_GT(infinite, 0u) << "the reproducer's divergence is inf";
  EXPECT_NE(events.find("\"kind\": \"non-finite\", \"message\": \"divergence = inf"), std::string::npos)
      << events;
}

TEST_F(Hardening, AFileSizeLimitFailsTheRunWithItsPathAndTheOsError) {
  // RLIMIT_FSIZE: any file of the run past 4 KiB fails to grow with EFBIG.
  const fs::path d = dir_ / "run";
  const pid_t pid = spawn_limited(
      std::vector<std::string>{pois, "run", ppois_manifest, "--out", d.string(), "--quiet", "--set",
                               "run.iterations=100000", "--set", "run.checkpoint_every=4"} +
          shape,
      dir_ / "child.out", dir_ / "child.err", RLIMIT_FSIZE, 4096);
  EXPECT_EQ(wait_exit(pid), 1);
  const std::string err = slurp(dir_ / "child.err");
  EXPECT_NE(err.find("cannot write " + d.string() + "/"), std::string::npos) << err;
  EXPECT_NE(err.find(": File too large"), std::string::npos) << err;
  const std::string summary = slurp(d / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
  const std::size_t k = whole_rows(d);
  ASSERT_GT(k, 4u);
  EXPECT_NE(summary.find("\"iterations\": " + std::to_string(k) + ","), std::string::npos) << summary;

  // Without the limit, the run continues from its last checkpoint as if nothing happened.
  const std::string n = "run.iterations=" + std::to_string(k + 2);
  Result r = run({"resume", d.string(), "--quiet", "--set", n});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  r = run({"run", ppois_manifest, "--out", (dir_ / "whole").string(), "--quiet", "--set", n}, shape);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(progress_without_timing(d), progress_without_timing(dir_ / "whole"));
}

TEST_F(Hardening, AFullDiskFailsTheRunAndKeepsTheSummaryTrue) {
  // A real full disk: a 64 KiB tmpfs in a private mount namespace (needs root).
  if (::geteuid() != 0 || std::system("unshare -m true >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "needs root and unshare(1) for a private tmpfs";
  const fs::path mount = dir_ / "small", out = dir_ / "copied";
  fs::create_directories(mount);
  fs::create_directories(out);
  const std::string run_dir = (mount / "run").string();
  std::string command = "mount -t tmpfs -o size=64k tmpfs " + mount.string() + " || exit 99; " + pois +
                        " run " + ppois_manifest + " --out " + run_dir +
                        " --quiet --set run.iterations=100000 --set run.episodes=10 --set run.horizon=50"
                        " --set run.threads=1 --set run.checkpoint_every=1 >" +
                        (dir_ / "child.out").string() + " 2>" + (dir_ / "child.err").string() +
                        "; echo $? >" + (out / "code").string() + "; cp " + run_dir + "/summary.json " +
                        run_dir + "/progress.csv " + run_dir + "/events.jsonl " + out.string();
  ASSERT_EQ(std::system(("unshare -m sh -c '" + command + "'").c_str()), 0);
  EXPECT_EQ(slurp(out / "code"), "1\n");
  const std::string err = slurp(dir_ / "child.err");
  EXPECT_NE(err.find("cannot write " + run_dir + "/"), std::string::npos) << err;
  EXPECT_NE(err.find(": No space left on device"), std::string::npos) << err;
  const std::string summary = slurp(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("No space left on device"), std::string::npos) << summary;
  const std::size_t k = whole_rows(out);
  ASSERT_GT(k, 0u);
  EXPECT_NE(summary.find("\"iterations\": " + std::to_string(k) + ","), std::string::npos) << summary;
  EXPECT_NE(slurp(out / "events.jsonl").find("\"kind\": \"failed\""), std::string::npos);
}

TEST_F(Hardening, SweepHandsOutSeedsLazilyAndChecksTheirArithmetic) {
  // The second seed of run.seed = 2^63 - 1 would overflow: refused, naming the flag.
  const fs::path top = dir_ / "top";
  Result r = run({"sweep", ppois_manifest, "--seeds", "2", "--out", top.string(), "--set",
                  "run.seed=9223372036854775807", "--set", "run.iterations=2"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.err.rfind("--seeds: 2 seeds from run.seed 9223372036854775807 go past the largest seed", 0), 0u)
      << r.err;
  EXPECT_FALSE(fs::exists(top / "seed-9223372036854775807"));

  // Every seed runs in OUT/seed-<s>: an override of run.output would be silently replaced.
  r = run({"sweep", ppois_manifest, "--seeds", "2", "--out", top.string(), "--set", "run.output=elsewhere"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.err.rfind("--set run.output=elsewhere: run.output is the sweep's to set", 0), 0u) << r.err;

  // 2^63 - 1 seeds from seed 1 reach exactly the largest seed: a valid sweep that starts
  // at once and keeps nothing per seed (under a 4 GiB address-space limit, in case).
  const fs::path out = dir_ / "sweep";
  const pid_t pid = spawn_limited(
      {pois, "sweep", ppois_manifest, "--seeds", "9223372036854775807", "--jobs", "1", "--out", out.string(),
       "--set", "run.iterations=2", "--set", "run.episodes=5", "--set", "run.horizon=20"},
      dir_ / "sweep.out", dir_ / "sweep.err", RLIMIT_AS, rlim_t{4} << 30);
  const bool third = wait_until([&] {
    return slurp(out / "seed-3" / "summary.json").find("\"status\": \"complete\"") != std::string::npos;
  });
  EXPECT_TRUE(third) << slurp(dir_ / "sweep.out") << slurp(dir_ / "sweep.err");
  std::string status = slurp("/proc/" + std::to_string(pid) + "/status");
  const auto hwm = status.find("VmHWM:");
  ASSERT_NE(hwm, std::string::npos);
  EXPECT_LT(std::stol(status.substr(hwm + 6)), 256L * 1024) << "kB of resident memory";
  // One sweep at a time in a sweep directory.
  r = run({"sweep", ppois_manifest, "--seeds", "2", "--out", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("in use by pois process " + std::to_string(pid) + " (sweep)"), std::string::npos)
      << r.err;
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 128 + SIGINT);
  EXPECT_NE(slurp(dir_ / "sweep.out").find("seed 1: complete"), std::string::npos);
}

TEST_F(Hardening, EvalNamesTheFileItRefusesAndNeedsTwoEpisodesForAnInterval) {
  const fs::path d = small_run("run", 3);
  const fs::path notes = dir_ / "notes.txt";
  std::ofstream(notes) << "not a checkpoint\n";
  Result r = run({"eval", notes.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind(notes.string() + ": ", 0), 0u) << r.err;
  // A checkpoint copied out of its run directory.
  const fs::path lone = dir_ / "lone.ckpt";
  fs::copy_file(pois::latest_checkpoint(d), lone);
  r = run({"eval", lone.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind(lone.string() + ": not a checkpoint in a run directory", 0), 0u) << r.err;

  r = run({"eval", d.string(), "--episodes", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("an interval needs at least 2 episodes"), std::string::npos) << r.out;
}

}  // namespace
