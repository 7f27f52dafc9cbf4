// [run] save_batches: batches/iteration-<k>.csv holds each episode's return, sampled
// parameters and importance weight at the accepted target; the iteration's estimate, ESS
// and bound recomputed from it equal progress.csv's columns.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

#include "workflow_support.hpp"

namespace workflow {
namespace {

const std::string lqg_ppois = std::string(POIS_MANIFEST_DIR) + "/lqg-ppois.toml";
const std::string lqg_apois = std::string(POIS_MANIFEST_DIR) + "/lqg-apois.toml";
const std::string lqg_pgpe = std::string(POIS_MANIFEST_DIR) + "/baselines/lqg-pgpe.toml";

double number(const std::string& cell) {
  return cell.empty() ? std::nan("") : std::stod(cell);
}

struct BatchFile {
  std::map<std::string, std::string> header;  // key=value of the first line
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  // cells
  std::vector<double> column(const std::string& name) const {
    const auto at = std::find(columns.begin(), columns.end(), name) - columns.begin();
    EXPECT_LT(static_cast<std::size_t>(at), columns.size()) << name;
    std::vector<double> v;
    for (const auto& r : rows) v.push_back(number(r.at(static_cast<std::size_t>(at))));
    return v;
  }
};

BatchFile read_batch(const fs::path& file) {
  const auto text = lines(slurp(file));
  BatchFile b;
  EXPECT_GE(text.size(), 2u) << file;
  if (text.size() < 2) return b;
  const std::string prefix = "# pois batch:";
  EXPECT_EQ(text[0].rfind(prefix, 0), 0u) << text[0];
  std::istringstream in(text[0].substr(prefix.size()));
  for (std::string kv; in >> kv;) b.header[kv.substr(0, kv.find('='))] = kv.substr(kv.find('=') + 1);
  b.columns = cells(text[1]);
  for (std::size_t i = 2; i < text.size(); ++i) {
    b.rows.push_back(cells(text[i]));
    EXPECT_EQ(b.rows.back().size(), b.columns.size()) << file << " line " << i + 1;
  }
  return b;
}

// progress.csv as column name -> value per row.
std::vector<std::map<std::string, double>> progress(const fs::path& run) {
  const auto text = lines(slurp(run / "progress.csv"));
  const auto header = cells(text.at(0));
  std::vector<std::map<std::string, double>> rows;
  for (std::size_t i = 1; i < text.size(); ++i) {
    const auto c = cells(text[i]);
    std::map<std::string, double> row;
    for (std::size_t j = 0; j < header.size(); ++j) row[header[j]] = number(c.at(j));
    rows.push_back(row);
  }
  return rows;
}

// progress.csv keeps 10 significant digits.
void expect_close(double expected, double actual, const std::string& what) {
  EXPECT_NEAR(actual, expected, 1e-8 * std::max(1.0, std::abs(expected))) << what;
}

struct Recomputed {
  double estimate, ess, bound;
};

// The POIS surrogate from the file alone (spec section 4), delta 0.4, bound max-d2, with
// d2 the iteration's divergence.
Recomputed recompute(const BatchFile& b, bool self_normalized, bool centred, double d2) {
  const std::vector<double> l = b.column("log_weight"), wn = b.column("normalized_weight");
  std::vector<double> f = b.column("discounted_return");
  const double n = static_cast<double>(f.size());
  if (centred) {
    const double mean = std::accumulate(f.begin(), f.end(), 0.0) / n;
    for (double& v : f) v -= mean;
  }
  double m = -INFINITY;
  for (double v : l) m = std::max(m, v);
  double s1 = 0, s2 = 0, is = 0, sn = 0, wsum = 0, fmax = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    s1 += std::exp(l[i] - m);
    s2 += std::exp(2 * (l[i] - m));
    is += std::exp(l[i]) * f[i] / n;
    sn += wn[i] * f[i];
    wsum += wn[i];
    fmax = std::max(fmax, std::abs(f[i]));
  }
  EXPECT_NEAR(wsum, 1.0, 1e-12);
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_NEAR(wn[i], std::exp(l[i] - m) / s1, 1e-14);
  Recomputed r;
  r.estimate = self_normalized ? sn : is;
  r.ess = s1 * s1 / s2;
  r.bound = r.estimate - fmax * std::sqrt(0.6 / 0.4) * std::sqrt(d2 / n);
  return r;
}

void expect_recomputes(const fs::path& run, std::size_t iterations, bool self_normalized, bool centred,
                       std::size_t thetas) {
  const auto rows = progress(run);
  ASSERT_EQ(rows.size(), iterations);
  for (std::size_t k = 1; k <= iterations; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "iteration-%06zu.csv", k);
    const BatchFile b = read_batch(run / "batches" / name);
    const auto& p = rows[k - 1];
    const std::string at = run.filename().string() + " iteration " + std::to_string(k);
    ASSERT_EQ(b.rows.size(), 12u) << at;
    EXPECT_EQ(b.header.at("iteration"), std::to_string(k));
    EXPECT_EQ(b.header.at("episodes"), "12");
    const std::vector<double> r = b.column("return");
    expect_close(p.at("return_mean"), std::accumulate(r.begin(), r.end(), 0.0) / 12.0, at + " return_mean");
    EXPECT_EQ(b.column("episode"), (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
    std::size_t theta_columns = 0;
    for (const auto& c : b.columns) theta_columns += c.rfind("theta_", 0) == 0;
    EXPECT_EQ(theta_columns, thetas) << at;
    if (k == iterations) {  // only measured: no update, no weights
      EXPECT_EQ(b.header.at("ess"), "");
      EXPECT_TRUE(std::isnan(b.column("log_weight")[0]));
      continue;
    }
    const double d2 = p.at("divergence");
    expect_close(d2, number(b.header.at("divergence")), at + " divergence");
    const Recomputed c = recompute(b, self_normalized, centred, d2);
    expect_close(p.at("estimate"), c.estimate, at + " estimate");
    expect_close(p.at("ess"), c.ess, at + " ess");
    expect_close(p.at("bound"), c.bound, at + " bound");
    expect_close(number(b.header.at("estimate")), c.estimate, at + " header estimate");
  }
}

const std::vector<std::string> batches = {
    "--set", "run.save_batches=true", "--set", "run.episodes=12",
    "--set", "run.threads=1",         "--set", "run.checkpoint_every=2"};

class BatchFiles : public Workflow {
 protected:
  fs::path saved_run(const std::string& name, const std::string& manifest, int iterations) {
    const fs::path d = dir_ / name;
    Result r = run({"run", manifest, "--out", d.string(), "--quiet", "--set",
                    "run.iterations=" + std::to_string(iterations)},
                   batches);
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    return d;
  }
};

TEST_F(BatchFiles, PPoisEstimateEssAndBoundRecomputeFromTheFile) {
  // lqg-ppois: self-normalised, returns not centred, max-d2, delta 0.4; 4 gain entries.
  expect_recomputes(saved_run("ppois", lqg_ppois, 4), 4, true, false, 4);
}

TEST_F(BatchFiles, APoisEstimateEssAndBoundRecomputeFromTheFile) {
  // lqg-apois: plain IS of centred returns, max-d2, delta 0.4; log_weight is the sum over
  // the episode's steps of the log ratio of action densities.
  expect_recomputes(saved_run("apois", lqg_apois, 4), 4, false, true, 0);
}

TEST_F(BatchFiles, BaselinesWriteReturnsAndThetasWithoutWeights) {
  const fs::path d = saved_run("pgpe", lqg_pgpe, 2);
  const BatchFile b = read_batch(d / "batches" / "iteration-000001.csv");
  EXPECT_EQ(b.header.at("algorithm"), "pgpe");
  EXPECT_TRUE(std::isnan(b.column("log_weight")[3]));
  EXPECT_TRUE(std::isnan(b.column("normalized_weight")[3]));
  EXPECT_TRUE(std::isfinite(b.column("theta_0")[3]));
}

TEST_F(BatchFiles, OffByDefault) {
  const fs::path d = dir_ / "plain";
  Result r = run({"run", lqg_ppois, "--out", d.string(), "--quiet", "--set", "run.iterations=2"}, small);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_FALSE(fs::exists(d / "batches"));
}

TEST_F(BatchFiles, ResumedRunWritesTheFilesOfAnUninterruptedOne) {
  const fs::path whole = saved_run("whole", lqg_ppois, 5);
  // A complete run of 3 (its last batch only measured) lengthened to 5: iteration 3 is
  // computed again and its file now has weights.
  const fs::path part = saved_run("part", lqg_ppois, 3);
  EXPECT_EQ(read_batch(part / "batches" / "iteration-000003.csv").header.at("ess"), "");
  // A stray temporary file of an interrupted write goes too.
  { std::ofstream(part / "batches" / "iteration-000003.csv.tmp") << "# pois batch: half"; }
  Result r = run({"resume", part.string(), "--quiet", "--set", "run.iterations=5"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(part / "batches"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names,
            (std::vector<std::string>{"iteration-000001.csv", "iteration-000002.csv", "iteration-000003.csv",
                                      "iteration-000004.csv", "iteration-000005.csv"}));
  for (const auto& n : names) EXPECT_EQ(slurp(part / "batches" / n), slurp(whole / "batches" / n)) << n;
  EXPECT_NE(read_batch(part / "batches" / "iteration-000003.csv").header.at("ess"), "");

  // A rerun (--force) starts without the old run's files; a resume that turns
  // save_batches off removes the files of the iterations it computes again.
  r = run(
      {"resume", whole.string(), "--quiet", "--set", "run.iterations=6", "--set", "run.save_batches=false"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(whole / "batches" / "iteration-000004.csv"));
  EXPECT_FALSE(fs::exists(whole / "batches" / "iteration-000005.csv"));
  EXPECT_FALSE(fs::exists(whole / "batches" / "iteration-000006.csv"));
  r = run({"run", lqg_ppois, "--out", part.string(), "--quiet", "--force", "--set", "run.iterations=2"},
          small);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::is_empty(part / "batches"));
}

}  // namespace
}  // namespace workflow
