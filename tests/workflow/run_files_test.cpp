// The files of a run directory under attack (issue 28, items 2, 3 and 7): a symbolic link
// where pois writes a file is refused and its target left alone; a FIFO, device or
// directory where pois reads a file is refused at once instead of blocking; a checkpoint
// of non-finite parameters or of another parameter count is refused saying so; a study
// child killed by SIGKILL is a failed run; plot survives values near the largest double;
// check-plugin refuses sizes that would exhaust memory.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "checkpoint/checkpoint.hpp"
#include "workflow_support.hpp"

namespace {

using namespace workflow;
const std::string& pois = workflow::pois;

using Args = std::vector<std::string>;
const std::string decoy_text = "a file outside the run directory\n";

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

class RunFiles : public Workflow {
 protected:
  // run() with a deadline: a command that blocks (on a FIFO) is killed and reported as -1,
  // so a hang fails the test instead of stopping the suite.
  Result run_timed(std::vector<std::string> args, double seconds = 30) {
    args.insert(args.begin(), pois);
    const pid_t pid = spawn(args, dir_ / "stdout", dir_ / "stderr");
    int status = 0;
    const bool ended = wait_until([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, seconds);
    if (!ended) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
    }
    Result r;
    r.code = ended && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir_ / "stdout");
    r.err = slurp(dir_ / "stderr");
    return r;
  }
  fs::path decoy() {
    const fs::path d = dir_ / "decoy.txt";
    std::ofstream(d, std::ios::binary | std::ios::trunc) << decoy_text;
    return d;
  }
  // `path` (a file or directory) replaced by a symbolic link to `target`.
  static void link(const fs::path& path, const fs::path& target) {
    fs::remove_all(path);
    fs::create_symlink(target, path);
  }
  static void fifo(const fs::path& path) {
    fs::remove_all(path);
    ASSERT_EQ(::mkfifo(path.c_str(), 0644), 0) << path;
  }
  // What each writing command says of a linked file: exit 2, the path first, and why.
  static void expect_link_refused(const Result& r, const fs::path& path) {
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_EQ(r.err.rfind(path.string() + ": is a symbolic link", 0), 0u) << r.err;
  }
};

TEST_F(RunFiles, ALinkWherePoisWritesIsRefusedAndItsTargetKept) {
  // The reproducers: pois.lock, pois.reserve and events.jsonl through a link were
  // emptied, overwritten with zeros, truncated or appended to; the others were replaced
  // (summary.json, manifest.toml: renamed over) or read from elsewhere (checkpoints).
  const fs::path source = small_run("source", 4);
  const fs::path target = decoy();
  const std::string checkpoint = pois::latest_checkpoint(source).filename().string();
  for (const std::string& name : Args{"pois.lock", "pois.reserve", "progress.csv", "events.jsonl",
                                      "summary.json", "manifest.toml", "checkpoints/" + checkpoint}) {
    SCOPED_TRACE(name);
    const fs::path d = dir_ / "linked";
    fs::remove_all(d);
    fs::copy(source, d, fs::copy_options::recursive);
    link(d / name, target);
    const std::string before = slurp(d / "progress.csv");
    expect_link_refused(run_timed({"resume", d.string(), "--quiet", "--set", "run.iterations=6"}), d / name);
    expect_link_refused(
        run_timed(Args{"run", ppois_manifest, "--out", d.string(), "--quiet", "--force"} + small), d / name);
    EXPECT_EQ(slurp(target), decoy_text);
    if (name != "progress.csv") {
      EXPECT_EQ(slurp(d / "progress.csv"), before) << "refused, yet changed";
    }
  }
}

TEST_F(RunFiles, ALinkedProgressFileNeverReplacesAnotherRunsRows) {
  // B/progress.csv -> ../A/progress.csv, then `pois run --out B --force`: A's rows were
  // replaced by B's, A could not resume, and plot drew B's curve for A.
  const fs::path a = small_run("A", 4);
  const fs::path b = small_run("B", 2);
  const std::string rows_of_a = slurp(a / "progress.csv");
  link(b / "progress.csv", fs::path("..") / "A" / "progress.csv");
  expect_link_refused(run_timed(Args{"run", ppois_manifest, "--out", b.string(), "--quiet", "--force",
                                     "--set", "run.seed=9"} +
                                small),
                      b / "progress.csv");
  EXPECT_EQ(slurp(a / "progress.csv"), rows_of_a);
  const Result r = run_timed({"resume", a.string(), "--quiet", "--set", "run.iterations=6"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(rows(a), 6u);
}

TEST_F(RunFiles, LinkedDirectoriesOfARunAreRefused) {
  // checkpoints/ -> another run's: resume would read its checkpoints and remove them;
  // batches/ -> elsewhere: a new run would delete that directory's iteration files.
  const fs::path other = small_run("other", 4);
  const std::string their_checkpoints = slurp(pois::latest_checkpoint(other));
  for (const std::string name : {"checkpoints", "batches"}) {
    SCOPED_TRACE(name);
    const fs::path d = small_run("run-" + name, 2);
    fs::create_directories(dir_ / "elsewhere");
    std::ofstream(dir_ / "elsewhere" / "iteration-000001.csv") << "not pois's\n";
    link(d / name, name == "checkpoints" ? other / "checkpoints" : dir_ / "elsewhere");
    expect_link_refused(run_timed({"resume", d.string(), "--quiet", "--set", "run.iterations=6"}), d / name);
    expect_link_refused(run_timed(Args{"run", ppois_manifest, "--out", d.string(), "--quiet", "--force",
                                       "--set", "run.save_batches=true"} +
                                  small),
                        d / name);
    EXPECT_EQ(slurp(pois::latest_checkpoint(other)), their_checkpoints);
    EXPECT_EQ(slurp(dir_ / "elsewhere" / "iteration-000001.csv"), "not pois's\n");
  }
}

TEST_F(RunFiles, ATemporaryFileLeftAsALinkIsReplacedNotWrittenThrough) {
  // <name>.tmp is pois's own scratch name (atomic replacement): whatever is there is
  // removed and made afresh, so the run goes on and the link's target is untouched.
  const fs::path d = small_run("run", 2);
  const fs::path target = decoy();
  for (const char* name : {"summary.json.tmp", "manifest.toml.tmp"}) link(d / name, target);
  link(d / "checkpoints" / "iteration-000004.ckpt.tmp", target);
  const Result r = run_timed({"resume", d.string(), "--quiet", "--set", "run.iterations=4"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(target), decoy_text);
  EXPECT_FALSE(fs::exists(d / "summary.json.tmp"));
  EXPECT_EQ(pois::read_checkpoint(d / "checkpoints" / "iteration-000004.ckpt").measured_iterations, 4u);
}

TEST_F(RunFiles, ATraceIntoTheRunDirectoryIsNotWrittenThroughALink) {
  const fs::path d = small_run("run", 2);
  const fs::path target = decoy();
  link(d / "trace.csv", target);
  const Result r = run_timed({"eval", d.string(), "--episodes", "2", "--trace", (d / "trace.csv").string()});
  expect_link_refused(r, d / "trace.csv");
  EXPECT_EQ(slurp(target), decoy_text);
  // A trace outside the run directory may be a link: the user's own file.
  const fs::path outside = dir_ / "trace-link.csv";
  link(outside, target);
  EXPECT_EQ(run_timed({"eval", d.string(), "--episodes", "2", "--trace", outside.string()}).code, 0);
  EXPECT_EQ(lines(slurp(target)).front().rfind("episode,t,observation_0", 0), 0u);
}

TEST_F(RunFiles, AFifoOrDirectoryWherePoisReadsIsRefusedAtOnce) {
  // The reproducer: `mkfifo F/progress.csv; pois resume F` blocked in open()
  // forever with the lock held; so did a FIFO events.jsonl, manifest.toml or checkpoint
  // (resume, eval) and progress.csv under plot.
  const fs::path source = small_run("source", 4);
  const std::string checkpoint = "checkpoints/" + pois::latest_checkpoint(source).filename().string();
  struct Case {
    std::string name;
    std::vector<std::string> commands;  // of resume, run, eval, plot
  };
  const std::vector<Case> cases = {
      {"progress.csv", {"resume", "run", "plot"}},  {"events.jsonl", {"resume", "run"}},
      {"manifest.toml", {"resume", "run", "eval"}}, {checkpoint, {"resume", "run", "eval"}},
      {"summary.json", {"resume", "run"}},          {"pois.lock", {"resume", "run"}},
      {"pois.reserve", {"resume", "run"}},
  };
  const fs::path d = dir_ / "special";
  for (const auto& c : cases)
    for (const bool as_fifo : {true, false}) {
      for (const auto& command : c.commands) {
        SCOPED_TRACE(c.name + (as_fifo ? " as a FIFO, " : " as a directory, ") + command);
        fs::remove_all(d);
        fs::copy(source, d, fs::copy_options::recursive);
        if (as_fifo)
          fifo(d / c.name);
        else
          fs::remove(d / c.name), fs::create_directory(d / c.name);
        std::vector<std::string> args;
        if (command == "resume") args = {"resume", d.string(), "--quiet", "--set", "run.iterations=6"};
        if (command == "run") args = {"run", ppois_manifest, "--out", d.string(), "--quiet", "--force"};
        if (command == "eval") args = {"eval", d.string(), "--episodes", "2"};
        if (command == "plot") args = {"plot", d.string(), "-o", (dir_ / "figure.svg").string(), "--no-png"};
        const Result r = run_timed(args + (command == "run" ? small : Args{}), 20);
        EXPECT_EQ(r.code, 2) << "-1: it blocked\n" << r.out << r.err;
        EXPECT_EQ(r.err.rfind((d / c.name).string() + ": is a " + (as_fifo ? "FIFO" : "directory"), 0), 0u)
            << r.err;
      }
    }
}

TEST_F(RunFiles, ASweepWithAFifoInASeedDirectoryFailsThatSeedWithoutBlocking) {
  // sweep and study read each seed's summary.json and progress.csv to decide what to keep.
  const fs::path out = dir_ / "sweep";
  const std::vector<std::string> sweep = {"sweep", ppois_manifest, "--seeds",    "2",     "--jobs",
                                          "1",     "--out",        out.string(), "--set", "run.iterations=3"};
  ASSERT_EQ(run_timed(sweep + small).code, 0);
  fifo(out / "seed-2" / "summary.json");
  fifo(out / "seed-1" / "progress.csv");
  const Result r = run_timed(sweep + small + Args{"--set", "run.iterations=4"});
  EXPECT_EQ(r.code, 1) << "-1: it blocked\n" << r.out << r.err;
  EXPECT_NE(r.out.find("seed 1: failed with exit code 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("seed 2: failed with exit code 2"), std::string::npos) << r.out;
  EXPECT_NE(slurp(out / "seed-2" / "pois.log").find("summary.json: is a FIFO"), std::string::npos);
}

// The latest checkpoint of `run`, its parameters changed by `change`, written back with a
// valid checksum.
template <typename Change>
fs::path rewrite_checkpoint(const fs::path& run, Change change) {
  const fs::path p = pois::latest_checkpoint(run);
  pois::Checkpoint c = pois::read_checkpoint(p);
  change(c.parameters);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << pois::format_checkpoint(c);
  return p;
}

TEST_F(RunFiles, ACheckpointOfNonFiniteParametersIsRefused) {
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(bad);
    fs::remove_all(dir_ / "run");
    const fs::path d = small_run("run", 4);
    const fs::path p = rewrite_checkpoint(d, [&](Eigen::VectorXd& x) { x[1] = bad; });
    const std::string value = std::isnan(bad) ? "nan" : bad > 0 ? "inf" : "-inf";
    for (const std::vector<std::string>& args :
         {Args{"resume", d.string(), "--quiet", "--set", "run.iterations=6"},
          Args{"eval", d.string(), "--episodes", "2"}}) {
      const Result r = run_timed(args);
      EXPECT_EQ(r.code, 2) << r.out << r.err;
      EXPECT_NE(r.err.find(p.string() + ": not a usable checkpoint: parameter 1 is " + value +
                           "; a run's parameters are finite"),
                std::string::npos)
          << r.err;
    }
    EXPECT_EQ(rows(d), 4u) << "training went on from a non-finite policy";
  }
}

TEST_F(RunFiles, EvalNamesTheParameterCountOfACheckpoint) {
  // Same experiment (fingerprint), one parameter fewer: the count is the reason, not
  // "does not belong to the experiment".
  const fs::path d = small_run("run", 4);
  const std::size_t n =
      static_cast<std::size_t>(pois::read_checkpoint(pois::latest_checkpoint(d)).parameters.size());
  const fs::path p = rewrite_checkpoint(d, [](Eigen::VectorXd& x) { x.conservativeResize(x.size() - 1); });
  const Result r = run_timed({"eval", d.string(), "--episodes", "2"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_EQ(r.err.rfind(p.string() + ": the checkpoint has " + std::to_string(n - 1) +
                            " parameters; the experiment of " + (d / "manifest.toml").string() + " has " +
                            std::to_string(n),
                        0),
            0u)
      << r.err;
}

TEST_F(RunFiles, PlotOfValuesNearTheLargestDoubleDrawsEveryPoint) {
  // return_mean spanning +-1.7e308: the range overflowed to inf and every coordinate was
  // -nan, so the series vanished with exit 0.
  const fs::path d = dir_ / "huge";
  fs::create_directories(d);
  std::ofstream(d / "progress.csv") << "iteration,episodes,timesteps,return_mean,return_std\n"
                                    << "1,10,100,1.7e308,0\n2,20,200,-1.7e308,0\n3,30,300,1.6e308,0\n"
                                    << "4,1.7e308,400,0,0\n";
  for (const std::string x : {"trajectories", "iterations"}) {
    SCOPED_TRACE(x);
    const fs::path svg = dir_ / ("huge-" + x + ".svg");
    const Result r = run_timed({"plot", d.string(), "-o", svg.string(), "--x", x, "--no-png"});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string text = slurp(svg);
    std::map<std::string, int> classes;
    EXPECT_EQ(check_xml(text, classes), "svg");
    EXPECT_EQ(text.find("nan"), std::string::npos) << text;
    EXPECT_EQ(text.find("inf"), std::string::npos) << text;
    const std::size_t at = text.find("class=\"mean\"");
    ASSERT_NE(at, std::string::npos);
    const std::size_t points = text.find("points=\"", at) + 8;
    const auto coordinates = text.substr(points, text.find('"', points) - points);
    EXPECT_EQ(std::count(coordinates.begin(), coordinates.end(), ','), 4) << coordinates;
  }
}

TEST_F(RunFiles, CheckPluginRefusesSizesThatWouldExhaustMemory) {
  // They were reported as the plugin's failures of std::bad_alloc (exit 1).
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--lanes", "1000000000"}, "--lanes 1000000000: must be in [2, 4096]"},
      {{"--steps", "9223372036854775807"}, "--steps 9223372036854775807: must be in [1, 1000000]"},
      {{"--lanes", "4096", "--steps", "1000"}, "--lanes 4096 with --steps 1000: at most 1000000 steps"},
  };
  for (const auto& [flags, message] : cases) {
    SCOPED_TRACE(message);
    const Result r = run_timed(Args{"check-plugin", "analytic"} + flags);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_EQ(r.err.rfind(message, 0), 0u) << r.err;
    EXPECT_EQ(r.out.find("FAIL"), std::string::npos) << r.out;
  }
  const Result r =
      run_timed({"check-plugin", "analytic", "--component", "lqg", "--lanes", "1000", "--steps", "1000"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
}

TEST_F(RunFiles, AStudyChildKilledBySigkillIsAFailedRunNotAnInterruption) {
  // The OOM killer's SIGKILL was reported as "study interrupted", exit 130, as if Ctrl-C.
  const fs::path file = dir_ / "one.toml", out = dir_ / "study";
  std::ofstream(file)
      << "[study]\niterations = 100000\nseeds = 1\n[[figure]]\nname = \"f\"\n[[figure.curve]]\n"
         "label = \"P-POIS\"\nmanifest = \""
      << ppois_manifest << "\"\n";
  const pid_t study = spawn({pois, "study", file.string(), "--out", out.string(), "--jobs", "1", "--set",
                             "run.episodes=20", "--set", "run.horizon=200", "--no-png"},
                            dir_ / "study.out", dir_ / "study.err");
  const fs::path seed = out / "f" / "p-pois" / "seed-1";
  ASSERT_TRUE(wait_until([&] { return rows(seed) >= 2; })) << slurp(dir_ / "study.err");
  const long child = std::strtol(slurp(seed / "pois.lock").c_str(), nullptr, 10);
  ASSERT_GT(child, 0);
  ::kill(static_cast<pid_t>(child), SIGKILL);
  int status = 0;
  ASSERT_TRUE(wait_until([&] { return ::waitpid(study, &status, WNOHANG) == study; }, 60));
  ASSERT_TRUE(WIFEXITED(status));
  const std::string printed = slurp(dir_ / "study.out");
  EXPECT_EQ(WEXITSTATUS(status), 1) << printed << slurp(dir_ / "study.err");
  EXPECT_NE(printed.find("f/p-pois seed 1: failed (killed by signal 9: Killed)"), std::string::npos)
      << printed;
  EXPECT_EQ(printed.find("interrupted"), std::string::npos) << printed;
}

}  // namespace
