// `pois validate` on the reproducers of issue 16 (numbers, memory, messages) and on a
// sample of manifest mutants, as a user meets it: every refusal exits 2 with
// FILE:LINE:COL or the --set flag first, nothing exits 1 or dies of a signal.
//
// POIS_TEST_EXECUTABLE, when set, replaces the pois built alongside (to run these
// against another build).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "manifest_mutants.hpp"

namespace fs = std::filesystem;

namespace {

const std::string manifests = POIS_MANIFEST_DIR;

std::string pois_executable() {
  const char* other = std::getenv("POIS_TEST_EXECUTABLE");
  return other && *other ? other : POIS_EXECUTABLE;
}

struct Result {
  int code = -1;  // -1: killed by a signal
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q.append("'\\''");
    else
      q.push_back(c);
  }
  q.push_back('\'');
  return q;
}

class ValidateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pois-validate-cli-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `pois validate MANIFEST --set o ...`, cut after 60 s (a hang is a failure too).
  Result validate(const std::string& manifest, const std::vector<std::string>& overrides = {}) {
    std::string cmd = "timeout -s KILL 60 " + quote(pois_executable()) + " validate " + quote(manifest);
    for (const auto& o : overrides) cmd += " --set " + quote(o);
    cmd += " >" + quote((dir_ / "stdout").string()) + " 2>" + quote((dir_ / "stderr").string());
    const int status = std::system(cmd.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (r.code == 137) r.code = -1;  // timeout's SIGKILL
    r.out = slurp(dir_ / "stdout");
    r.err = slurp(dir_ / "stderr");
    return r;
  }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  // Exit 2 with the flag first on stderr, and `fragment` in the message.
  void expect_refused_at_flag(const Result& r, const std::string& flag, const std::string& fragment) {
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_EQ(r.err.rfind("--set " + flag + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  }

  fs::path dir_;
};

std::string paper(const std::string& name) {
  return manifests + "/paper/" + name;
}
std::string shipped(const std::string& name) {
  return manifests + "/" + name;
}

// 1-based line and column of `needle`'s first character in `text`.
std::string position_of(const std::string& text, const std::string& needle) {
  const std::size_t pos = text.find(needle);
  if (pos == std::string::npos) return "(not found)";
  const std::size_t line_start = text.rfind('\n', pos) == std::string::npos ? 0 : text.rfind('\n', pos) + 1;
  const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n');
  return std::to_string(line) + ":" + std::to_string(pos - line_start + 1);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

}  // namespace

// Issue 16, item 5: "exits 0, with NaN return columns and null parameters".
TEST_F(ValidateCli, RefusesAnInfiniteHyperpolicyStd) {
  expect_refused_at_flag(validate(paper("acrobot-ppois.toml"), {"hyperpolicy.initial_std=inf"}),
                         "hyperpolicy.initial_std=inf", "must be finite, got inf");
}

// Item 5: inf accepted by open-ended reals (x_limit, clip, alpha, eta, d_max, step_size).
TEST_F(ValidateCli, RefusesInfForEveryOpenEndedReal) {
  expect_refused_at_flag(validate(shipped("cartpole-classic-ppois.toml"), {"environment.x_limit=inf"}),
                         "environment.x_limit=inf", "must be finite");
  expect_refused_at_flag(validate(shipped("lqg-apois.toml"), {"policy.clip=inf"}), "policy.clip=inf",
                         "must be finite");
  expect_refused_at_flag(validate(shipped("lqg-ppois.toml"), {"divergence.alpha=inf"}),
                         "divergence.alpha=inf", "must be finite");
  expect_refused_at_flag(validate(shipped("lqg-ppois.toml"), {"step.eta=inf"}), "step.eta=inf",
                         "must be finite");
  expect_refused_at_flag(validate(shipped("cartpole-classic-ppois-nlopt.toml"), {"step.d_max=inf"}),
                         "step.d_max=inf", "must be finite");
  expect_refused_at_flag(validate(shipped("lqg-ppois.toml"), {"step.component=fixed", "step.step_size=inf"}),
                         "step.step_size=inf", "must be finite");
  expect_refused_at_flag(validate(shipped("lqg-ppois.toml"), {"environment.a=[-inf]"}),
                         "environment.a=[-inf]", "element 0 must be finite");
}

// Item 5: "algorithm.delta=1e-320, whose penalty weight is infinite".
TEST_F(ValidateCli, RefusesADeltaWhosePenaltyWeightOverflows) {
  expect_refused_at_flag(validate(shipped("lqg-ppois.toml"), {"algorithm.delta=1e-320"}),
                         "algorithm.delta=1e-320", "penalty weight");
  EXPECT_EQ(validate(shipped("lqg-ppois.toml"), {"algorithm.delta=1e-300"}).code, 0);
}

// Item 4's bound lives in the [run] schema: refused at once, no threads started.
TEST_F(ValidateCli, RefusesAMillionThreads) {
  expect_refused_at_flag(validate(shipped("lqg-ppois.toml"), {"run.threads=1000000"}), "run.threads=1000000",
                         "must be in [0, 1024], got 1000000");
}

// Item 6: sizes that exhaust memory "fail as std::bad_alloc, exit 1".
TEST_F(ValidateCli, RefusesBatchesThatCannotFitInMemory) {
  expect_refused_at_flag(validate(shipped("lqg-ppois.toml"), {"run.episodes=9223372036854775807"}),
                         "run.episodes=9223372036854775807", "must be in [1, 10000000]");
  // A-POIS keeps every step: 1e7 x 1e8 steps is far beyond any machine.
  expect_refused_at_flag(
      validate(shipped("lqg-apois.toml"), {"run.episodes=10000000", "run.horizon=100000000"}),
      "run.episodes=10000000", "lower run.episodes or run.horizon");
  expect_refused_at_flag(validate(paper("cartpole-apois-deep.toml"), {"policy.hidden=[1e9]"}),
                         "policy.hidden=[1e9]", "must be in [1, 100000]");
  // Within the per-layer bound, but 1e10 parameters: refused at the [policy] table.
  const std::string deep = slurp(paper("cartpole-apois-deep.toml"));
  auto r = validate(paper("cartpole-apois-deep.toml"), {"policy.hidden=[100000, 100000]"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind(paper("cartpole-apois-deep.toml") + ":" + position_of(deep, "[policy]") + ": ", 0),
            0u)
      << r.err;
  EXPECT_NE(r.err.find("make the policy smaller"), std::string::npos) << r.err;
}

// Item 8: "n-pois: n-pois:" doubled; "order 0.000000" for alpha = 1e-320.
TEST_F(ValidateCli, AlgorithmRefusalsNameTheAlgorithmOnceAndPrintTheOrder) {
  auto doubled =
      validate(paper("cartpole-npois-deep.toml"), {"algorithm.bound=max-d2", "divergence.component=kl"});
  EXPECT_EQ(doubled.code, 2) << doubled.err;
  EXPECT_NE(doubled.err.find("n-pois: bound 'max-d2'"), std::string::npos) << doubled.err;
  EXPECT_EQ(doubled.err.find("n-pois: n-pois:"), std::string::npos) << doubled.err;
  auto tiny = validate(shipped("lqg-ppois.toml"), {"divergence.alpha=1e-320"});
  EXPECT_EQ(tiny.code, 2) << tiny.err;
  EXPECT_NE(tiny.err.find("has order 1e-320"), std::string::npos) << tiny.err;
  EXPECT_EQ(tiny.err.find("0.000000"), std::string::npos) << tiny.err;
}

// Item 8: "component refusals point at the table header rather than the key".
TEST_F(ValidateCli, ComponentRefusalsPointAtTheKey) {
  const std::string text = replaced(slurp(shipped("lqg-ppois.toml")), "a = [1.0]", "a = [1.0, 2.0, 3.0]");
  const fs::path file = write("lqg-three.toml", text);
  auto r = validate(file.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind(file.string() + ":" + position_of(text, "[1.0, 2.0, 3.0]") + ": ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("\"environment.a\" needs 1 or dimension = 2 values, got 3"), std::string::npos)
      << r.err;
  expect_refused_at_flag(validate(shipped("lqg-ppois.toml"), {"divergence.alpha=1"}), "divergence.alpha=1",
                         "KL divergence");
}

// The split of item 5's second reproducer: a = 100 is a valid value whose dynamics
// diverge; validation refuses only the value itself out of range.
TEST_F(ValidateCli, ValidatesTheValuesNotTheDynamics) {
  EXPECT_EQ(validate(shipped("lqg-ppois.toml"), {"environment.a=[100.0]", "run.horizon=200"}).code, 0);
  expect_refused_at_flag(validate(shipped("lqg-ppois.toml"), {"environment.a=[100.5]"}),
                         "environment.a=[100.5]", "must be in [-100, 100]");
}

// A sample of the in-process fuzz through the executable: exit codes and messages.
TEST_F(ValidateCli, MutantsExitZeroOrTwoWithTheirPlace) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(manifests))
    if (e.is_regular_file() && e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  int accepted = 0, refused = 0;
  for (std::size_t i = 0; i < files.size(); i += 3) {
    const pois::fuzz::MutantMaker maker(slurp(files[i]), 77, i);
    for (std::uint64_t k = 0; k < 3; ++k) {
      const pois::fuzz::Mutant m = maker.make(k);
      const fs::path file = write("mutant.toml", m.text);
      const Result r = validate(file.string(), m.overrides);
      const std::string label = files[i].filename().string() + ": " + m.description;
      ASSERT_TRUE(r.code == 0 || r.code == 2) << label << ": exit " << r.code << "\n" << r.err;
      if (r.code == 0) {
        ++accepted;
        EXPECT_FALSE(m.non_finite) << label;
        continue;
      }
      ++refused;
      bool placed = r.err.rfind(file.string() + ":", 0) == 0;
      for (const auto& o : m.overrides) placed = placed || r.err.rfind("--set " + o + ": ", 0) == 0;
      EXPECT_TRUE(placed) << label << ": " << r.err;
    }
  }
  EXPECT_GT(refused, 0);
  std::printf("%d refused, %d accepted\n", refused, accepted);
}

// Issue 28, items 5 and 6: integer settings were cut to 32 bits (epochs=4294967326 ran as
// 30, minibatch=4294967297 as 1, 2147483648 as a negative count) or exhausted memory
// (minibatch=1e12: bad_alloc, exit 1). Each is refused at its flag, against its type and a
// sensible limit, before anything runs.
TEST_F(ValidateCli, RefusesIntegerSettingsBeyondTheirTypeAndLimits) {
  const std::string ppo = manifests + "/baselines/cartpole-classic-ppo.toml";
  const std::string trpo = manifests + "/baselines/cartpole-classic-trpo.toml";
  for (const char* o :
       {"algorithm.epochs=2147483648", "algorithm.epochs=4294967326", "algorithm.epochs=-2147483648",
        "algorithm.minibatch=4294967297", "algorithm.minibatch=4294967296", "algorithm.minibatch=2147483648",
        "algorithm.minibatch=1000000000000"})
    expect_refused_at_flag(validate(ppo, {o}), o, "must be in [1, ");
  for (const char* o : {"algorithm.cg_iterations=4294967297", "algorithm.max_backtracks=2147483648"})
    expect_refused_at_flag(validate(trpo, {o}), o, "must be in [1, 10000]");
  for (const char* o : {"step.max_iterations=4294967297", "step.max_iterations=2147483648"})
    expect_refused_at_flag(validate(shipped("lqg-ppois.toml"), {o}), o, "must be in [1, 1000000]");
  EXPECT_EQ(validate(ppo, {"algorithm.epochs=10000", "algorithm.minibatch=100000000"}).code, 0);
}

// Algorithms are found by name over every plugin library; an unknown name lists the known
// ones, a plugin that lacks the algorithm lists what it has.
TEST_F(ValidateCli, AlgorithmNamesAndPluginsAreRefusedAtTheirKeys) {
  const std::string text =
      "[algorithm]\nname = \"p-pios\"\n\n[policy]\nplugin = \"gaussian\"\n"
      "component = \"linear-controller\"\n\n[environment]\nplugin = \"analytic\"\n"
      "component = \"lqg\"\n";
  const fs::path bad = write("bad.toml", text);
  Result r = validate(bad.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(
      r.err.rfind(bad.string() + ":" + position_of(text, "\"p-pios\"") + ": unknown algorithm \"p-pios\"", 0),
      0u)
      << r.err;
  for (const char* known : {"a-pois", "n-pois", "p-pois", "pgpe", "ppo", "reinforce", "trpo"})
    EXPECT_NE(r.err.find(known), std::string::npos) << known << "\n" << r.err;

  const std::string wrong = replaced(text, "name = \"p-pios\"", "name = \"p-pois\"\nplugin = \"baselines\"");
  const fs::path other = write("other.toml", wrong);
  r = validate(other.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(
      r.err.find("plugin \"baselines\" has no algorithm \"p-pois\" (it has: pgpe, ppo, reinforce, trpo)"),
      std::string::npos)
      << r.err;

  const std::string named = replaced(text, "name = \"p-pios\"", "name = \"p-pois\"\nplugin = \"pois\"");
  EXPECT_EQ(validate(write("named.toml", named).string()).code, 0);
  const std::string missing = replaced(text, "name = \"p-pios\"", "name = \"p-pois\"\nplugin = \"poiss\"");
  r = validate(write("missing.toml", missing).string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("no plugin library \"poiss\""), std::string::npos) << r.err;
}
