// The `pois` executable as a user meets it: exit codes, messages, run directories.
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string pois = POIS_EXECUTABLE;
const std::string plugin_dir = POIS_TEST_PLUGIN_DIR;

struct Result {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Appended piecewise: GCC 12's -Wrestrict misfires on "'" + s + "'" at -O2.
std::string quote(const std::string& s) {
  std::string q;
  q.reserve(s.size() + 2);
  q.push_back('\'');
  q.append(s);
  q.push_back('\'');
  return q;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pois-cli-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result run(const std::vector<std::string>& args) {
    std::string cmd = quote(pois);
    for (const auto& a : args) cmd.append(" ").append(quote(a));
    cmd.append(" >").append(quote((dir_ / "stdout").string()));
    cmd.append(" 2>").append(quote((dir_ / "stderr").string()));
    int status = std::system(cmd.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir_ / "stdout");
    r.err = slurp(dir_ / "stderr");
    return r;
  }

  fs::path write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  std::string walk_manifest(const std::string& env = "walk") {
    return "[run]\nseed = 2\niterations = 4\nepisodes = 20\nhorizon = 30\nthreads = 2\n\n"
           "[plugins]\npaths = [\"" +
           plugin_dir +
           "\"]\n\n"
           "[algorithm]\nname = \"p-pois\"\ndelta = 0.4\n\n"
           "[environment]\nplugin = \"testkit\"\ncomponent = \"" +
           env +
           "\"\n\n"
           "[policy]\nplugin = \"gaussian\"\ncomponent = \"linear-controller\"\n";
  }

  fs::path dir_;
};

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) out.push_back(line);
  return out;
}

}  // namespace

TEST_F(Cli, VersionAndHelpExitZero) {
  auto v = run({"--version"});
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("pois 0.1.0"), std::string::npos) << v.out;
  auto h = run({"--help"});
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("run"), std::string::npos);
  EXPECT_NE(h.out.find("validate"), std::string::npos);
  EXPECT_NE(h.out.find("plugins"), std::string::npos);
  for (const char* command : {"resume", "eval", "sweep", "plot"})
    EXPECT_NE(h.out.find(command), std::string::npos) << command;
}

TEST_F(Cli, BadFlagsAreBadInput) {
  auto none = run({});
  EXPECT_EQ(none.code, 2) << none.err;
  auto bogus = run({"run", "--bogus"});
  EXPECT_EQ(bogus.code, 2);
  EXPECT_NE(bogus.err.find("--bogus"), std::string::npos) << bogus.err;
  auto missing = run({"validate"});
  EXPECT_EQ(missing.code, 2);
}

// Integer flags are checked on their text: CLI11 alone would turn --seed -1 into 2^64 - 1
// and 99999999999999999999 into the type's largest value, and go on.
TEST_F(Cli, IntegerFlagsOutOfTheirTypeAreRefusedNotWrapped) {
  const std::vector<std::vector<std::string>> cases = {
      {"eval", "somewhere", "--seed", "-1"},
      {"eval", "somewhere", "--seed", "18446744073709551616"},
      {"eval", "somewhere", "--episodes", "99999999999999999999"},
      {"eval", "somewhere", "--episodes", "1e3"},
      {"sweep", "m.toml", "--out", "x", "--seeds", "99999999999999999999"},
      {"study", "s.toml", "--out", "x", "--jobs", "99999999999999999999"},
      {"check-plugin", "gaussian", "--lanes", "2.5"}};
  for (const auto& args : cases) {
    const auto r = run(args);
    EXPECT_EQ(r.code, 2) << args[2] << " " << args.back();
    EXPECT_NE(r.err.find(args[args.size() - 2] + ": must be an integer in ["), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("got " + args.back()), std::string::npos) << r.err;
  }
  // 2^64 - 1 itself is a seed.
  const auto largest = run({"eval", (dir_ / "absent").string(), "--seed", "18446744073709551615"});
  EXPECT_EQ(largest.err.find("--seed"), std::string::npos) << largest.err;
}

TEST_F(Cli, ValidateReportsFileLineAndColumn) {
  auto ok = write("ok.toml", walk_manifest());
  auto good = run({"validate", ok.string()});
  EXPECT_EQ(good.code, 0) << good.err;
  EXPECT_NE(good.out.find("valid"), std::string::npos);

  auto bad = write("bad.toml", walk_manifest() + "bias = \"yes\"\n");
  auto r = run({"validate", bad.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind(bad.string() + ":22:8: \"policy.bias\" expects a boolean, got a string", 0), 0u)
      << r.err;

  auto absent = run({"validate", (dir_ / "absent.toml").string()});
  EXPECT_EQ(absent.code, 2);
  EXPECT_NE(absent.err.find("cannot read manifest file"), std::string::npos) << absent.err;
}

TEST_F(Cli, SetOverridesAreTypedAndNamed) {
  auto ok = write("ok.toml", walk_manifest());
  auto r = run({"validate", ok.string(), "--set", "run.seed=abc"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("--set run.seed=abc: \"run.seed\" expects an integer, got a string", 0), 0u) << r.err;
  auto range = run({"validate", ok.string(), "--set", "run.episodes=0"});
  EXPECT_EQ(range.code, 2);
  EXPECT_NE(range.err.find("--set run.episodes=0"), std::string::npos) << range.err;
}

TEST_F(Cli, SwitchingASlotsComponentWithSetDropsTheOldComponentsParameters) {
  auto m = write("step.toml", walk_manifest() +
                                  "\n[step]\nplugin = \"linesearch\"\ncomponent = \"parabolic\"\neta = 3.0\n"
                                  "max_iterations = 7\n");
  // eta and max_iterations belong to the parabolic line search; the fixed step has neither.
  auto r = run({"run", m.string(), "--out", (dir_ / "fixed").string(), "--quiet", "--set",
                "step.component=fixed", "--set", "step.step_size=0.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("--set step.component=fixed: dropped eta, max_iterations from [step]"),
            std::string::npos)
      << r.err;
  const std::string resolved = slurp(dir_ / "fixed" / "manifest.toml");
  EXPECT_NE(resolved.find("component = \"fixed\""), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("step_size = 0.5"), std::string::npos) << resolved;
  EXPECT_EQ(resolved.find("eta ="), std::string::npos) << resolved;
  // The same component again keeps the file's parameters, and says nothing.
  auto same = run({"validate", m.string(), "--set", "step.component=parabolic"});
  EXPECT_EQ(same.code, 0) << same.err;
  EXPECT_EQ(same.err.find("dropped"), std::string::npos) << same.err;
  // A parameter the new component does not have, given by --set, is still refused by name.
  auto bad = run({"validate", m.string(), "--set", "step.component=fixed", "--set", "step.eta=2"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--set step.eta=2"), std::string::npos) << bad.err;
}

TEST_F(Cli, RunWritesProgressManifestAndSummary) {
  auto m = write("walk.toml", walk_manifest());
  const fs::path out = dir_ / "run";
  auto r =
      run({"run", m.string(), "--out", out.string(), "--set", "run.iterations=3", "--set", "run.seed=5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("iter 3/3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("complete: 3 iterations, 60 episodes"), std::string::npos) << r.out;

  auto rows = lines(slurp(out / "progress.csv"));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(
      rows[0].rfind("iteration,episodes,timesteps,return_mean,return_std,return_min,return_max,wall_s", 0),
      0u)
      << rows[0];
  EXPECT_EQ(rows[1].rfind("1,20,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[3].rfind("3,60,", 0), 0u) << rows[3];

  const std::string copy = slurp(out / "manifest.toml");
  EXPECT_NE(copy.find("seed = 5\n"), std::string::npos) << copy;
  EXPECT_NE(copy.find("iterations = 3\n"), std::string::npos) << copy;
  EXPECT_NE(copy.find("component = \"parabolic\""), std::string::npos) << copy;  // the default, written out
  EXPECT_NE(slurp(out / "summary.json").find("\"status\": \"complete\""), std::string::npos);

  // The resolved copy is itself a manifest that reproduces the run.
  const fs::path again = dir_ / "again";
  auto r2 = run({"run", (out / "manifest.toml").string(), "--out", again.string()});
  ASSERT_EQ(r2.code, 0) << r2.err;
  auto rows2 = lines(slurp(again / "progress.csv"));
  ASSERT_EQ(rows2.size(), rows.size());
  for (std::size_t i = 1; i < rows.size(); ++i) {
    // Everything up to wall_s is reproducible.
    auto cut = [](const std::string& s) {
      std::size_t pos = 0;
      for (int c = 0; c < 7; ++c) pos = s.find(',', pos) + 1;
      return s.substr(0, pos);
    };
    EXPECT_EQ(cut(rows2[i]), cut(rows[i]));
  }
}

TEST_F(Cli, RefusesToOverwriteARunUnlessForced) {
  auto m = write("walk.toml", walk_manifest());
  const fs::path out = dir_ / "run";
  ASSERT_EQ(run({"run", m.string(), "--out", out.string(), "--quiet"}).code, 0);
  auto again = run({"run", m.string(), "--out", out.string()});
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("already holds a run"), std::string::npos) << again.err;
  EXPECT_EQ(run({"run", m.string(), "--out", out.string(), "--force", "--quiet"}).code, 0);
}

TEST_F(Cli, AFailingComponentIsReportedWithItsNameAndExitsOne) {
  auto m = write("throw.toml", walk_manifest("throwing-task") + "\n");
  const fs::path out = dir_ / "run";
  // One thread, one lane: 20 episodes of 30 steps per iteration, so step call 700 is
  // step 10 of episode 3 (counting from 0) in iteration 2.
  auto r = run({"run", m.string(), "--out", out.string(), "--set", "environment.after=700", "--set",
                "run.threads=1", "--set", "run.lanes=1"});
  EXPECT_EQ(r.code, 1) << r.err;
  // The method, the iteration and the episode.
  EXPECT_NE(r.err.find("component testkit/throwing-task, step() in iteration 2, episode 3: boom in step"),
            std::string::npos)
      << r.err;
  EXPECT_NE(slurp(out / "summary.json").find("\"status\": \"failed\""), std::string::npos);
  // events.jsonl records the failure at the iteration in progress, not the last finished one.
  const std::string events = slurp(out / "events.jsonl");
  const auto failed = events.rfind("{\"iteration\": ");
  ASSERT_NE(failed, std::string::npos) << events;
  EXPECT_EQ(events.compare(failed, 17, "{\"iteration\": 2, "), 0) << events;
  EXPECT_NE(events.find("\"failed\"", failed), std::string::npos) << events;
}

TEST_F(Cli, PluginsListsComponentsAndVerbosePrintsParameters) {
  auto plain = run({"plugins", "--path", plugin_dir});
  EXPECT_EQ(plain.code, 0) << plain.err;
  EXPECT_NE(plain.out.find("walk"), std::string::npos) << plain.out;
  EXPECT_NE(plain.out.find("linear-controller"), std::string::npos) << plain.out;
  EXPECT_NE(plain.out.find("mean-value               value-function"), std::string::npos) << plain.out;
  EXPECT_NE(plain.out.find("linear-feature           value-function"), std::string::npos) << plain.out;

  auto verbose = run({"plugins", "--verbose", "--path", plugin_dir});
  // The foreign and other-ABI test libraries are reported, and make the exit code 2.
  EXPECT_EQ(verbose.code, 2);
  EXPECT_NE(verbose.err.find("ABI mismatch"), std::string::npos) << verbose.err;
  EXPECT_NE(verbose.err.find("not a pois plugin"), std::string::npos) << verbose.err;
  EXPECT_NE(verbose.out.find("start"), std::string::npos) << verbose.out;
  EXPECT_NE(verbose.out.find("in [-5, 5]"), std::string::npos) << verbose.out;
  EXPECT_NE(verbose.out.find("mean-value  [value-function]"), std::string::npos) << verbose.out;
  EXPECT_NE(verbose.out.find("reg_coeff"), std::string::npos) << verbose.out;
  EXPECT_NE(verbose.out.find("p-pois"), std::string::npos) << verbose.out;
  EXPECT_NE(verbose.out.find("max_offline_iterations"), std::string::npos) << verbose.out;

  auto bad = run({"plugins", "--path", (dir_ / "nowhere").string()});
  EXPECT_EQ(bad.code, 2);
}

TEST_F(Cli, PluginsReportsALibraryShadowedByOneEarlierInTheSearchOrder) {
  const fs::path first = dir_ / "first", second = dir_ / "second";
  fs::create_directories(first);
  fs::create_directories(second);
  fs::copy_file(fs::path(plugin_dir) / "pois-testkit.so", first / "pois-testkit.so");
  fs::copy_file(fs::path(plugin_dir) / "pois-testkit.so", second / "pois-testkit.so");
  auto r = run({"plugins", "--path", first.string(), "--path", second.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string used = fs::weakly_canonical(first / "pois-testkit.so").string();
  const std::string hidden = fs::weakly_canonical(second / "pois-testkit.so").string();
  EXPECT_NE(r.out.find("plugin testkit  (" + used + ")"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shadowed (not used"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  " + hidden + "  shadowed by " + used + "\n"), std::string::npos) << r.out;
  // Without a second copy nothing is shadowed.
  auto alone = run({"plugins", "--path", first.string()});
  EXPECT_EQ(alone.out.find("shadowed"), std::string::npos) << alone.out;
}

TEST_F(Cli, PlainLinesWhenNotATerminalAndQuietSilencesThem) {
  auto m = write("walk.toml", walk_manifest());
  auto r = run({"run", m.string(), "--out", (dir_ / "plain").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find('\r'), std::string::npos);
  EXPECT_NE(r.out.find("iter 1/4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("iter 4/4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("eta"), std::string::npos) << r.out;
  auto q = run({"run", m.string(), "--out", (dir_ / "quiet").string(), "--quiet"});
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_EQ(q.out.find("iter "), std::string::npos) << q.out;
  EXPECT_NE(q.out.find("complete: 4 iterations"), std::string::npos) << q.out;
}

namespace {

// `pois run MANIFEST --out OUT` on a pseudo-terminal, with `variable`=1 set when given:
// everything it wrote there, and its exit status (-1: it did not exit).
struct TerminalRun {
  int code = -1;
  std::string text;
};
TerminalRun run_on_terminal(const std::string& manifest, const std::string& out,
                            const char* variable = nullptr) {
  TerminalRun r;
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) return r;
  if (pid == 0) {
    if (variable) ::setenv(variable, "1", 1);
    ::execl(pois.c_str(), pois.c_str(), "run", manifest.c_str(), "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) break;  // EIO once the child has exited
    r.text.append(buf, static_cast<std::size_t>(n));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  return r;
}

}  // namespace

TEST_F(Cli, LiveLineOnATerminal) {
  auto m = write("walk.toml", walk_manifest());
  const TerminalRun run = run_on_terminal(m.string(), (dir_ / "live").string());
  const std::string& text = run.text;
  EXPECT_EQ(run.code, 0) << text;
  // Each iteration rewrites the same line: carriage return and erase, no newline between.
  EXPECT_NE(text.find("\r\033[Kiter 1/4"), std::string::npos) << text;
  const auto fourth = text.find("\r\033[Kiter 4/4");
  ASSERT_NE(fourth, std::string::npos) << text;
  const auto first = text.find("\r\033[Kiter 1/4");
  EXPECT_EQ(text.substr(first, fourth - first).find('\n'), std::string::npos) << text;
  for (const char* field : {"return", "bound", "ess", "steps/s", "elapsed", "eta"})
    EXPECT_NE(text.find(field, fourth), std::string::npos) << field;
  // The last batch is measured, not optimised: "-", never "nan", on the live line too.
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  EXPECT_NE(text.find("bound -  ess -", fourth), std::string::npos) << text.substr(fourth);
}

// Issue 27, item 6: Open MPI's mpirun gives every rank a pseudo-terminal, whatever its own
// output goes to; a process an MPI launcher started prints plain lines, never "\r\e[K".
TEST_F(Cli, PlainLinesUnderAnMpiLauncherEvenOnATerminal) {
  auto m = write("walk.toml", walk_manifest());
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    SCOPED_TRACE(variable);
    const TerminalRun run = run_on_terminal(m.string(), (dir_ / variable).string(), variable);
    const std::string& text = run.text;
    EXPECT_EQ(run.code, 0) << text;
    EXPECT_EQ(text.find('\033'), std::string::npos) << text;
    // One line per iteration (the terminal turns "\n" into "\r\n").
    for (const char* line : {"iter 1/4", "iter 2/4", "iter 3/4", "iter 4/4"})
      EXPECT_NE(text.find(std::string("\n") + line), std::string::npos) << line << "\n" << text;
  }
}

// Issue 27, item 10: "1 iteration", never "1 iterations" (the helper: tests/workflow/figure_test.cpp).
TEST_F(Cli, PrintedCountsAgreeWithTheirNumber) {
  auto m = write("walk.toml", walk_manifest());
  const fs::path out = dir_ / "one";
  auto r =
      run({"run", m.string(), "--out", out.string(), "--set", "run.iterations=1", "--set", "run.threads=1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(": 1 iteration x 20 episodes, horizon 30, 1 thread\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("complete: 1 iteration, 20 episodes, "), std::string::npos) << r.out;
  auto e = run({"eval", out.string(), "--episodes", "2"});
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_NE(e.out.find(" after 1 iteration ("), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("(Student t, 2 episodes)"), std::string::npos) << e.out;
  auto s = run(
      {"sweep", m.string(), "--seeds", "1", "--out", (dir_ / "sweep").string(), "--set", "run.iterations=1"});
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.out.find(": 1 seed from 2, 1 at a time, "), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("over 1 seed)"), std::string::npos) << s.out;
  auto p = run({"plot", out.string(), "-o", (dir_ / "one.svg").string(), "--no-png"});
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_NE(p.out.find("(1 series)"), std::string::npos) << p.out;
}

TEST_F(Cli, PlainLinesShowADashForWhatAnIterationDoesNotCompute) {
  auto m = write("walk.toml", walk_manifest());
  auto r = run({"run", m.string(), "--out", (dir_ / "plain").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  // The last batch is measured, not optimised: no bound, no ESS.
  const auto last = r.out.substr(r.out.find("iter 4/4"));
  EXPECT_NE(last.find("bound          -  ess      -"), std::string::npos) << last;
}
