// The statistics of a study (framework/campaign/statistics.hpp, study_statistics.hpp),
// each against a direct computation: the IQM by hand, Welch's test against a textbook
// example, the bootstraps against a long-double reimplementation with the same draws, the
// power against the classic table of seeds per group.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "campaign/statistics.hpp"
#include "campaign/study_statistics.hpp"
#include "pois/rng.hpp"

namespace pois::campaign {
namespace {

TEST(Statistics, InterquartileMeanCutsAQuarterOfTheCountFromEachEnd) {
  // n = 9: int(9 / 4) = 2 cut from each end of 1..8, 100 leaves 3..7.
  EXPECT_DOUBLE_EQ(interquartile_mean({100, 1, 2, 3, 4, 5, 6, 7, 8}), 5.0);
  // n = 4: one from each end of 1, 2, 3, 10.
  EXPECT_DOUBLE_EQ(interquartile_mean({10, 3, 1, 2}), 2.5);
  // n = 3 and n = 2: int(n / 4) = 0, the mean.
  EXPECT_DOUBLE_EQ(interquartile_mean({1, 2, 9}), 4.0);
  EXPECT_DOUBLE_EQ(interquartile_mean({1, 2}), 1.5);
  // n = 8: two cut from each end of 1..8: (3 + 4 + 5 + 6) / 4.
  EXPECT_DOUBLE_EQ(interquartile_mean({8, 7, 6, 5, 4, 3, 2, 1}), 4.5);
  EXPECT_DOUBLE_EQ(median({5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  // numpy.percentile's linear interpolation: rank 0.3 * 4 = 1.2 between 20 and 30.
  EXPECT_DOUBLE_EQ(quantile_of_sorted({10, 20, 30, 40, 50}, 0.3), 22.0);
}

// Wikipedia, "Welch's t-test", example 1: t = -2.46, nu = 25.0, p = 0.021. The finer digits
// are the same formulas evaluated directly (p by Simpson's rule over the t density).
TEST(Statistics, WelchTestMatchesTheTextbookExample) {
  const std::vector<double> a{27.5, 21.0, 19.0, 23.6, 17.0, 17.9, 16.9, 20.1,
                              21.9, 22.6, 23.1, 19.6, 19.0, 21.7, 21.4};
  const std::vector<double> b{27.1, 22.0, 20.8, 23.4, 23.4, 23.5, 25.8, 22.0,
                              24.8, 20.2, 21.9, 22.1, 22.9, 20.5, 24.4};
  const Welch w = welch_test(a, b);
  EXPECT_NEAR(w.t, -2.46, 0.005);
  EXPECT_NEAR(w.df, 25.0, 0.05);
  EXPECT_NEAR(w.p, 0.021, 0.0005);
  EXPECT_NEAR(w.t, -2.45535639828601, 1e-12);
  EXPECT_NEAR(w.df, 24.98852929023142, 1e-10);
  EXPECT_NEAR(w.p, 0.021378001462862, 1e-9);
  EXPECT_NEAR(welch_test(b, a).t, 2.45535639828601, 1e-12);
  EXPECT_TRUE(std::isnan(welch_test({1.0, 1.0}, {2.0, 2.0}).p));  // no spread: no test
}

TEST(Statistics, ProbabilityOfImprovementIsTheMannWhitneyShare) {
  // 1 beats 0; 2 ties 2 twice and beats 0; 3 beats all three: (1 + 2 + 3) / 9.
  EXPECT_DOUBLE_EQ(probability_of_improvement({1, 2, 3}, {2, 2, 0}), 6.0 / 9.0);
  EXPECT_DOUBLE_EQ(probability_of_improvement({2, 2, 0}, {1, 2, 3}), 3.0 / 9.0);
}

// The same draws in long double: Rng::derive(seed, b, stratum, 0), floor(uniform() * n).
long double iqm_long(std::vector<long double> x) {
  std::sort(x.begin(), x.end());
  const std::size_t cut = x.size() / 4;
  long double s = 0;
  for (std::size_t i = cut; i < x.size() - cut; ++i) s += x[i];
  return s / static_cast<long double>(x.size() - 2 * cut);
}

long double quantile_long(const std::vector<long double>& v, long double q) {
  const long double at = q * static_cast<long double>(v.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, v.size() - 1);
  return v[below] + (at - static_cast<long double>(below)) * (v[above] - v[below]);
}

TEST(Statistics, BootstrapsEqualALongDoubleReferenceWithTheSameSeed) {
  const std::vector<double> x{412.5, 480.25, 351.0, 499.75, 467.0, 298.5, 455.125};
  const std::size_t samples = 4000;
  const std::uint64_t seed = 12345;
  const Interval got = bootstrap_interval(x, interquartile_mean, samples, seed);
  std::vector<long double> stats;
  for (std::size_t b = 0; b < samples; ++b) {
    Rng rng = Rng::derive(seed, b, 0, 0);
    std::vector<long double> r;
    for (std::size_t i = 0; i < x.size(); ++i)
      r.push_back(
          x[std::min(static_cast<std::size_t>(rng.uniform() * static_cast<double>(x.size())), x.size() - 1)]);
    stats.push_back(iqm_long(r));
  }
  std::sort(stats.begin(), stats.end());
  EXPECT_NEAR(got.lo, static_cast<double>(quantile_long(stats, 0.025L)), 1e-9);
  EXPECT_NEAR(got.hi, static_cast<double>(quantile_long(stats, 0.975L)), 1e-9);
  EXPECT_LT(got.lo, got.hi);
  // Seeded: the same interval again, another with another seed.
  const Interval again = bootstrap_interval(x, interquartile_mean, samples, seed);
  EXPECT_EQ(again.lo, got.lo);
  EXPECT_EQ(again.hi, got.hi);

  // The probability of improvement's interval: x as stratum 0, y as stratum 1.
  const std::vector<double> y{401.0, 350.5, 330.25, 470.0, 299.0};
  const Interval poi = probability_of_improvement_interval(x, y, samples, seed);
  std::vector<long double> p;
  for (std::size_t b = 0; b < samples; ++b) {
    Rng rx = Rng::derive(seed, b, 0, 0), ry = Rng::derive(seed, b, 1, 0);
    std::vector<double> a, c;
    for (std::size_t i = 0; i < x.size(); ++i) a.push_back(x[static_cast<std::size_t>(rx.uniform() * 7.0)]);
    for (std::size_t i = 0; i < y.size(); ++i) c.push_back(y[static_cast<std::size_t>(ry.uniform() * 5.0)]);
    long double u = 0;
    for (double i : a)
      for (double j : c) u += i > j ? 1.0L : i == j ? 0.5L : 0.0L;
    p.push_back(u / 35.0L);
  }
  std::sort(p.begin(), p.end());
  EXPECT_NEAR(poi.lo, static_cast<double>(quantile_long(p, 0.025L)), 1e-12);
  EXPECT_NEAR(poi.hi, static_cast<double>(quantile_long(p, 0.975L)), 1e-12);
}

// Cohen's table for a two-sided test at 0.05 with power 0.8: 17 per group for d = 1, 26
// for d = 0.8, 64 for d = 0.5. Power of 20 per group at d = 1 (df 38): 0.869.
TEST(Statistics, WelchPowerGivesTheClassicSeedsPerGroup) {
  EXPECT_NEAR(welch_power(1.0, 1.0, 1.0, 20), 0.869, 0.001);
  auto seeds = [](double d) {
    return seeds_for_power([d](std::size_t n) { return welch_power(d, 1.0, 1.0, n); }, 1000);
  };
  EXPECT_EQ(seeds(1.0), 17u);
  EXPECT_EQ(seeds(0.8), 26u);
  EXPECT_EQ(seeds(0.5), 64u);
  EXPECT_EQ(seeds(0.01), 0u);  // past 1000 seeds
  // Bisection finds the first n whatever the doubling passed.
  EXPECT_EQ(seeds_for_power([](std::size_t n) { return n >= 37 ? 0.9 : 0.1; }, 1000), 37u);
  EXPECT_EQ(seeds_for_power([](std::size_t n) { return n >= 2 ? 0.9 : 0.1; }, 1000), 2u);
  // Two clearly separated samples: resampled Welch tests reject nearly always with 5 seeds.
  const std::vector<double> a{10, 11, 12, 10.5, 11.5}, b{0, 1, 2, 0.5, 1.5};
  EXPECT_GT(bootstrap_power(a, b, 5, 1000, 7), 0.95);
}

std::vector<std::vector<std::string>> csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

TEST(Statistics, StudyFilesHaveTheIssuesColumnsAndTheDirectNumbers) {
  const std::vector<CurveFinals> curves{{"cp", "A", {1, 2, 3, 4, 100}, 40},
                                        {"cp", "B", {0, 1, 2, 3, 4}, 40},
                                        {"mc", "A", {5, 6}, 20},
                                        {"mc", "B", {1, 2}, 20}};
  const StudyStatistics s = study_statistics(curves, {{"cp", 0, 10}, {"mc", 0, 10}}, 2000);
  const auto stats = csv(s.statistics_csv);
  ASSERT_EQ(stats.size(), 5u);
  EXPECT_EQ(s.statistics_csv.substr(0, s.statistics_csv.find('\n')),
            "figure,curve,seeds,trajectories,mean,mean_lo,mean_hi,median,iqm,iqm_lo,iqm_hi");
  EXPECT_EQ(stats[1][0], "cp");
  EXPECT_EQ(stats[1][2], "5");
  EXPECT_EQ(std::stod(stats[1][4]), 22.0);  // the mean
  EXPECT_EQ(std::stod(stats[1][7]), 3.0);   // the median
  EXPECT_EQ(std::stod(stats[1][8]), 3.0);   // the IQM: one cut from each end of five
  EXPECT_FALSE(stats[1][9].empty());
  // Two seeds: the intervals are left empty, with a warning.
  EXPECT_TRUE(stats[3][5].empty() && stats[3][6].empty() && stats[3][9].empty() && stats[3][10].empty());
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings[0].find("mc/A: intervals from 2 seeds are not meaningful"), std::string::npos);

  const auto pairs = csv(s.pairs_csv);
  EXPECT_EQ(s.pairs_csv.substr(0, s.pairs_csv.find('\n')),
            "figure,curve_a,curve_b,welch_t,welch_df,welch_p,probability_of_improvement,poi_lo,poi_hi");
  ASSERT_EQ(pairs.size(), 3u);  // one pair per figure
  EXPECT_NEAR(std::stod(pairs[1][3]), welch_test(curves[0].finals, curves[1].finals).t, 1e-9);
  EXPECT_NEAR(std::stod(pairs[1][6]), probability_of_improvement(curves[0].finals, curves[1].finals), 1e-9);
  EXPECT_TRUE(pairs[2][7].empty());

  const auto power = csv(s.power_csv);
  ASSERT_EQ(power.size(), 3u);
  EXPECT_EQ(power[0][0], "figure");
  EXPECT_EQ(power[2][5], "4");  // mc: 5.5 - 1.5

  // Normalised by (x - 0) / 10: A's scores are 0.1 .. 0.4, 10 and 0.5, 0.6.
  const auto agg = csv(s.aggregate_scores_csv);
  ASSERT_EQ(agg.size(), 3u);
  EXPECT_EQ(agg[1][0], "A");
  EXPECT_EQ(agg[1][1], "2");  // figures
  EXPECT_EQ(agg[1][2], "7");  // scores
  // IQM of the 7 pooled scores: int(7 / 4) = 1 cut from each end of 0.1 0.2 0.3 0.4 0.5 0.6 10.
  EXPECT_NEAR(std::stod(agg[1][3]), (0.2 + 0.3 + 0.4 + 0.5 + 0.6) / 5, 1e-9);
  // Mean of the per-figure means: (2.2 + 0.55) / 2; optimality gap: mean of 1 - min(x, 1).
  EXPECT_NEAR(std::stod(agg[1][6]), (2.2 + 0.55) / 2, 1e-9);
  EXPECT_NEAR(std::stod(agg[1][12]), (0.9 + 0.8 + 0.7 + 0.6 + 0 + 0.5 + 0.4) / 7, 1e-9);
  ASSERT_EQ(s.profiles.size(), 2u);
  EXPECT_DOUBLE_EQ(s.profiles[0].fraction.front(), 1.0);  // every score is above the lowest tau (0)
}

}  // namespace
}  // namespace pois::campaign
