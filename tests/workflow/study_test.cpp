// `pois study`: the paper's linear study, shortened (2 seeds, a few iterations, small
// batches), runs every task and algorithm end to end, resumes, and plots; an interrupted
// study continues to the result of an uninterrupted one.
#include <map>

#include "checkpoint/checkpoint.hpp"
#include "workflow_support.hpp"

namespace workflow {

namespace {

const std::string linear_study = std::string(POIS_STUDY_DIR) + "/paper-linear.toml";
const std::vector<std::string> figures = {"cartpole",
                                          "inverted-pendulum",
                                          "mountain-car",
                                          "acrobot",
                                          "double-inverted-pendulum-mujoco",
                                          "double-inverted-pendulum-box2d",
                                          "swimmer"};
const std::vector<std::string> curves = {"a-pois", "p-pois", "trpo", "ppo"};
const std::vector<std::string> short_batches = {"--set", "run.episodes=6", "--set", "run.horizon=30",
                                                "--no-png"};

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

}  // namespace

class Study : public Workflow {};

TEST_F(Study, ShortPaperStudyRunsResumesAndPlotsEveryTaskAndAlgorithm) {
  const fs::path out = dir_ / "study";
  Result r =
      run({"study", linear_study, "--out", out.string(), "--seeds", "2", "--iterations", "2", "--jobs", "2"},
          short_batches);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  ASSERT_TRUE(fs::exists(out / "study.toml"));

  // One row per curve: 7 tasks x 4 algorithms, each 2 seeds at the budget of 2 x 6 episodes.
  const auto table = lines(slurp(out / "final.csv"));
  ASSERT_EQ(table.size(), 1 + figures.size() * curves.size()) << slurp(out / "final.csv");
  EXPECT_EQ(table[0],
            "figure,curve,seeds,iterations,trajectories,return_mean,return_ci_low,return_ci_high,paper,wall_"
            "s,cpu_s");
  for (std::size_t i = 1; i < table.size(); ++i) {
    const auto c = cells(table[i]);
    ASSERT_EQ(c.size(), 11u) << table[i];
    EXPECT_EQ(c[2], "2") << table[i];
    EXPECT_EQ(c[3], "2") << table[i];
    EXPECT_EQ(c[4], "12") << table[i];
    for (int k : {5, 6, 7, 9, 10}) EXPECT_TRUE(std::isfinite(std::stod(c[k]))) << table[i];
    EXPECT_LE(std::stod(c[6]), std::stod(c[5]));
    EXPECT_GE(std::stod(c[7]), std::stod(c[5]));
  }
  // The Cart-Pole row carries the paper's A-POIS value from the study file.
  EXPECT_NE(slurp(out / "final.csv").find("cartpole,A-POIS,2,2,12,"), std::string::npos);
  EXPECT_NE(table[1].find(",4500,"), std::string::npos) << table[1];

  for (const auto& f : figures) {
    const std::string svg = slurp(out / (f + ".svg"));
    ASSERT_FALSE(svg.empty()) << f;
    EXPECT_EQ(count(svg, "<g class=\"series\""), curves.size()) << f;
    EXPECT_NE(svg.find("over 2 seeds; budget 12 trajectories"), std::string::npos) << f;
    for (const auto& c : curves) {
      const fs::path curve = out / f / c;
      EXPECT_EQ(lines(slurp(curve / "aggregate.csv")).size(), 3u) << curve;
      for (int s = 1; s <= 2; ++s) {
        const fs::path seed = curve / ("seed-" + std::to_string(s));
        EXPECT_EQ(rows(seed), 2u) << seed;
        EXPECT_EQ(lines(slurp(seed / "cost.csv")).size(), 2u) << seed;
      }
    }
  }
  // Paper marks: Cart-Pole has all four, Mountain Car none.
  EXPECT_EQ(count(slurp(out / "cartpole.svg"), "<g class=\"reference\""), 4u);
  EXPECT_EQ(count(slurp(out / "mountain-car.svg"), "<g class=\"reference\""), 0u);

  // The same command again runs nothing and gives the same table.
  const std::string before = slurp(out / "final.csv");
  r = run({"study", linear_study, "--out", out.string(), "--seeds", "2", "--iterations", "2"}, short_batches);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("56 runs already had their budget, kept"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("started"), std::string::npos) << r.out;
  const auto strip_cost = [](const std::string& csv) {
    std::string o;
    for (const auto& l : lines(csv)) o += l.substr(0, l.rfind(',', l.rfind(',') - 1)) + "\n";
    return o;
  };
  EXPECT_EQ(strip_cost(slurp(out / "final.csv")), strip_cost(before));

  // A longer budget resumes every run; its aggregates equal those of a fresh study.
  r = run({"study", linear_study, "--out", out.string(), "--seeds", "2", "--iterations", "3", "--figure",
           "cartpole", "--figure", "swimmer"},
          short_batches);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("cartpole/a-pois seed 1: resumed"), std::string::npos) << r.out;
  const fs::path fresh = dir_ / "fresh";
  r = run({"study", linear_study, "--out", fresh.string(), "--seeds", "2", "--iterations", "3", "--figure",
           "cartpole", "--figure", "swimmer"},
          short_batches);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const std::string f : {"cartpole", "swimmer"})
    for (const auto& c : curves) {
      EXPECT_EQ(lines(slurp(out / f / c / "aggregate.csv")).size(), 4u);
      EXPECT_EQ(slurp(out / f / c / "aggregate.csv"), slurp(fresh / f / c / "aggregate.csv"))
          << f << "/" << c;
    }

  // `pois plot` redraws every figure of a study directory.
  const fs::path figs = dir_ / "figures";
  r = run({"plot", out.string(), "-o", figs.string(), "--no-png"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const auto& f : figures) {
    std::map<std::string, int> classes;
    EXPECT_EQ(check_xml(slurp(figs / (f + ".svg")), classes), "svg") << f;
    EXPECT_EQ(classes["series"], 4) << f;
  }
}

TEST_F(Study, InterruptedStudyContinuesToTheSameResult) {
  const fs::path out = dir_ / "study";
  const std::vector<std::string> shape = {"--figure", "cartpole",        "--seeds",
                                          "1",        "--set",           "run.episodes=10",
                                          "--set",    "run.horizon=100", "--no-png"};
  std::vector<std::string> args = {pois,     "study", linear_study,   "--out", out.string(),
                                   "--jobs", "2",     "--iterations", "100000"};
  args.insert(args.end(), shape.begin(), shape.end());
  const pid_t pid = spawn(args, dir_ / "study.out", dir_ / "study.err");
  const fs::path first = out / "cartpole" / "a-pois" / "seed-1",
                 second = out / "cartpole" / "p-pois" / "seed-1";
  ASSERT_TRUE(wait_until([&] { return rows(first) >= 3 && rows(second) >= 3; }));
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 128 + SIGINT) << slurp(dir_ / "study.out") << slurp(dir_ / "study.err");
  EXPECT_NE(slurp(dir_ / "study.out").find("study interrupted"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "final.csv"));
  EXPECT_FALSE(fs::exists(out / "cartpole" / "a-pois" / "aggregate.csv"));
  ASSERT_FALSE(pois::latest_checkpoint(first).empty());
  const std::size_t most = std::max(rows(first), rows(second));

  std::vector<std::string> resume = {"study",      linear_study,   "--out",
                                     out.string(), "--iterations", std::to_string(most + 2)};
  Result r = run(resume, shape);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("cartpole/a-pois seed 1: resumed"), std::string::npos) << r.out;
  const fs::path fresh = dir_ / "fresh";
  r = run({"study", linear_study, "--out", fresh.string(), "--iterations", std::to_string(most + 2)}, shape);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const auto& c : curves) {
    EXPECT_EQ(slurp(out / "cartpole" / c / "aggregate.csv"), slurp(fresh / "cartpole" / c / "aggregate.csv"))
        << c;
    EXPECT_EQ(progress_without_timing(out / "cartpole" / c / "seed-1"),
              progress_without_timing(fresh / "cartpole" / c / "seed-1"))
        << c;
  }
}

TEST_F(Study, RefusesBadStudyFilesAtTheirKey) {
  const fs::path file = dir_ / "bad.toml";
  const std::string manifest = std::string(POIS_MANIFEST_DIR) + "/cartpole-classic-ppois.toml";
  auto study = [&](const std::string& text, std::vector<std::string> extra = {}) {
    std::ofstream(file) << text;
    std::vector<std::string> args = {"study", file.string(), "--out", (dir_ / "out").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args);
  };
  const std::string curve =
      "[[figure]]\nname = \"f\"\n[[figure.curve]]\nlabel = \"A\"\nmanifest = \"" + manifest + "\"\n";
  Result r = study("[study]\niterations = 2\nseed = 3\n" + curve);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.toml:3:8: unknown key 'seed'"), std::string::npos) << r.err;
  r = study(curve);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("has no budget"), std::string::npos) << r.err;
  r = study(
      "[study]\niterations = 2\n[[figure]]\nname = \"f\"\n[[figure.curve]]\nlabel = \"A\"\nmanifest = "
      "\"nope.toml\"\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.toml:7:12: no manifest file"), std::string::npos) << r.err;
  r = study("[study]\niterations = 2\n" + curve + "paper = \"high\"\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.toml:8:9: 'paper' must be a finite number"), std::string::npos) << r.err;
  // A manifest value the curve's `set` breaks is refused at that flag, naming the curve.
  r = study("[study]\niterations = 2\n" + curve + "set = [\"run.episodes=0\"]\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--set run.episodes=0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("in curve 'A' of figure 'f', "), std::string::npos) << r.err;
  r = study("[study]\niterations = 2\n" + curve, {"--figure", "g"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--figure g: the study has no such figure (it has f)"), std::string::npos) << r.err;
  r = study("[study]\niterations = 2\n" + curve, {"--seeds", "0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--seeds: must be in [1, 1000]"), std::string::npos) << r.err;
  r = study("[study]\niterations = 2\n" + curve, {"--seeds", "1001"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--seeds: must be in [1, 1000]"), std::string::npos) << r.err;
  r = study("[study]\niterations = 2\n" + curve, {"--iterations", "100000001"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--iterations: must be in [1, 100000000]"), std::string::npos) << r.err;
  // The study sets every run's seed, budget and directory: an override of one would be
  // silently replaced, so the file's `set` and --set refuse them.
  r = study("[study]\niterations = 2\n" + curve + "set = [\"run.seed=3\"]\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.toml:8:8: run.seed is the study's to set"), std::string::npos) << r.err;
  r = study("[study]\niterations = 2\nset = [\"run.iterations=9\"]\n" + curve);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.toml:3:8: run.iterations is the study's to set"), std::string::npos) << r.err;
  r = study("[study]\niterations = 2\n" + curve, {"--set", "run.output=elsewhere"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--set run.output=elsewhere: run.output is the study's to set"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "f"));

  // A curve whose manifest changed after its runs started is refused, not mixed.
  r = study("[study]\niterations = 1\n" + curve, {"--set", "run.episodes=4", "--set", "run.horizon=10"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  r = study("[study]\niterations = 1\n" + curve, {"--set", "run.episodes=5", "--set", "run.horizon=10"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("was started from a different manifest or set"), std::string::npos) << r.err;
}

TEST_F(Study, EveryOtherStudyFileRunsShortened) {
  // The deep, ablation, swing-up and P-POIS exploration studies, one seed of one short iteration: every
  // manifest and override they name still resolves and runs, so a change elsewhere
  // cannot break a documented command unnoticed.
  const std::map<std::string, std::size_t> studies = {{"paper-deep.toml", 9},
                                                      {"baseline-ablations.toml", 7},
                                                      {"swing-up-angle.toml", 4},
                                                      {"ppois-exploration.toml", 6}};
  for (const auto& [file, rows_expected] : studies) {
    SCOPED_TRACE(file);
    const fs::path out = dir_ / ("short-" + file);
    const Result r = run({"study", std::string(POIS_STUDY_DIR) + "/" + file, "--out", out.string(), "--seeds",
                          "1", "--iterations", "1", "--jobs", "2"},
                         short_batches);
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(lines(slurp(out / "final.csv")).size(), 1 + rows_expected) << slurp(out / "final.csv");
  }
}

TEST_F(Study, QuotesLabelsInFinalCsv) {
  // A label with a comma and a quote stays one CSV cell (RFC 4180).
  const fs::path file = dir_ / "labels.toml", out = dir_ / "labels";
  std::ofstream(file) << "[study]\niterations = 1\n[[figure]]\nname = \"f\"\n[[figure.curve]]\n"
                         "label = 'PPO, \"clip\" 0.2'\nmanifest = \""
                      << POIS_MANIFEST_DIR << "/cartpole-classic-ppois.toml\"\n";
  const Result r = run({"study", file.string(), "--out", out.string(), "--set", "run.episodes=4", "--set",
                        "run.horizon=10", "--no-png"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto table = lines(slurp(out / "final.csv"));
  ASSERT_EQ(table.size(), 2u) << slurp(out / "final.csv");
  EXPECT_EQ(table[1].rfind("f,\"PPO, \"\"clip\"\" 0.2\",1,1,4,", 0), 0u) << table[1];
}

TEST_F(Study, RefusesADamagedCostFileAtItsLineBeforeRunning) {
  // final.csv's wall_s and cpu_s sum every seed's cost.csv, so a damaged one is an error
  // naming the cell, found before any run starts, not a cost silently left out.
  const fs::path file = dir_ / "cost.toml", out = dir_ / "cost";
  std::ofstream(file) << "[study]\niterations = 1\nseeds = 2\n[[figure]]\nname = \"f\"\n[[figure.curve]]\n"
                         "label = \"P-POIS\"\nmanifest = \""
                      << POIS_MANIFEST_DIR << "/cartpole-classic-ppois.toml\"\n";
  const std::vector<std::string> shape = {"--set", "run.episodes=4", "--set", "run.horizon=10", "--no-png"};
  Result r = run({"study", file.string(), "--out", out.string()}, shape);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const fs::path cost = out / "f" / "p-pois" / "seed-2" / "cost.csv";
  const std::string good = slurp(cost);
  ASSERT_EQ(lines(good).size(), 2u) << good;
  EXPECT_EQ(lines(good)[0], "command,wall_s,user_s,system_s,exit_code");

  const std::vector<std::pair<std::string, std::string>> damaged = {
      {good + "run,0.5,abc,0.1,0\n", "cost.csv:3:9: user_s 'abc' is not a non-negative number"},
      {good + "run,0.5\n", "cost.csv:3:5: has fewer cells"},
      {good + "run,0.5,0.1,0.1,0,7\n", "cost.csv:3:17: has more cells"},
      {good + "resume,nan,0.1,0.1,0\n", "cost.csv:3:8: wall_s 'nan' is not a non-negative number"},
      {good + "fit,1,1,1,0\n", "cost.csv:3:1: command 'fit' is neither run nor resume"},
      {"wall,user\n", "cost.csv:1:1: is not a study cost file"},
      {"", "cost.csv:1:1: is not a study cost file"},
  };
  for (const auto& [text, message] : damaged) {
    SCOPED_TRACE(text);
    std::ofstream(cost, std::ios::binary | std::ios::trunc) << text;
    r = run({"study", file.string(), "--out", out.string(), "--iterations", "2"}, shape);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("started"), std::string::npos) << r.out;
    EXPECT_EQ(rows(out / "f" / "p-pois" / "seed-1"), 1u);
  }
  // Mended, the same command runs on and final.csv counts both invocations.
  std::ofstream(cost, std::ios::binary | std::ios::trunc) << good;
  r = run({"study", file.string(), "--out", out.string(), "--iterations", "2"}, shape);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(lines(slurp(cost)).size(), 3u);
}

}  // namespace workflow
