#include "campaign/study_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "campaign/csv_cells.hpp"
#include "campaign/statistics.hpp"

namespace pois::campaign {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// Intervals need at least this many seeds to mean anything.
constexpr std::size_t fewest_for_intervals = 3;

// A seed for each statistic, from its names: reproducible, and different per curve.
std::uint64_t seed_of(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

double sd(const std::vector<double>& x) {
  return mean_interval(x).sd;
}

double mean_of(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

// Across figures (tasks), as rliable's aggregate functions: the IQM and the optimality gap
// of all scores pooled, the mean and the median of the per-figure means.
struct Aggregates {
  double iqm, mean, median, gap;
};

Aggregates aggregates(const std::vector<std::vector<double>>& strata) {
  std::vector<double> pooled, means;
  for (const auto& s : strata) {
    pooled.insert(pooled.end(), s.begin(), s.end());
    means.push_back(mean_of(s));
  }
  double gap = 0;
  for (double v : pooled) gap += 1.0 - std::min(v, 1.0);
  return {interquartile_mean(pooled), mean_of(means), campaign::median(means),
          gap / static_cast<double>(pooled.size())};
}

// Fraction of runs above tau, averaged over figures (rliable's run-score distribution).
double above(const std::vector<std::vector<double>>& sorted_strata, double tau) {
  double sum = 0;
  for (const auto& s : sorted_strata)
    sum += static_cast<double>(s.end() - std::upper_bound(s.begin(), s.end(), tau)) /
           static_cast<double>(s.size());
  return sum / static_cast<double>(sorted_strata.size());
}

}  // namespace

StudyStatistics study_statistics(const std::vector<CurveFinals>& curves,
                                 const std::vector<FigureScale>& scales, std::size_t samples) {
  StudyStatistics out;
  std::ostringstream stats, pairs, power;
  stats << "figure,curve,seeds,trajectories,mean,mean_lo,mean_hi,median,iqm,iqm_lo,iqm_hi\n";
  pairs << "figure,curve_a,curve_b,welch_t,welch_df,welch_p,probability_of_improvement,poi_lo,poi_hi\n";
  power << "figure,curve_a,curve_b,seeds_a,seeds_b,difference,welch_power,seeds_needed_welch,bootstrap_power,"
           "seeds_needed_bootstrap\n";
  for (const auto& c : curves) {
    const std::size_t n = c.finals.size();
    const bool intervals = n >= fewest_for_intervals;
    if (!intervals)
      out.warnings.push_back(
          c.figure + "/" + c.curve + ": intervals from " + std::to_string(n) + " seed" + (n == 1 ? "" : "s") +
          " are not meaningful; statistics.csv and pairs.csv leave them empty (run more seeds)");
    const MeanInterval m = mean_interval(c.finals);
    Interval iqm{nan, nan};
    if (intervals)
      iqm = bootstrap_interval(c.finals, interquartile_mean, samples,
                               seed_of("iqm/" + c.figure + "/" + c.curve));
    stats << csv_text(c.figure) << "," << csv_text(c.curve) << "," << n << "," << csv_number(c.trajectories)
          << "," << csv_number(m.mean) << "," << csv_number(intervals ? m.mean - m.half_width : nan) << ","
          << csv_number(intervals ? m.mean + m.half_width : nan) << "," << csv_number(median(c.finals)) << ","
          << csv_number(interquartile_mean(c.finals)) << "," << csv_number(iqm.lo) << ","
          << csv_number(iqm.hi) << "\n";
  }
  // Every pair of curves of a figure, in the study's order.
  for (std::size_t i = 0; i < curves.size(); ++i)
    for (std::size_t j = i + 1; j < curves.size(); ++j) {
      const CurveFinals &a = curves[i], &b = curves[j];
      if (a.figure != b.figure) continue;
      const std::string names = a.figure + "/" + a.curve + "/" + b.curve;
      const Welch w = welch_test(a.finals, b.finals);
      const bool intervals =
          a.finals.size() >= fewest_for_intervals && b.finals.size() >= fewest_for_intervals;
      Interval poi{nan, nan};
      if (intervals)
        poi = probability_of_improvement_interval(a.finals, b.finals, samples, seed_of("poi/" + names));
      pairs << csv_text(a.figure) << "," << csv_text(a.curve) << "," << csv_text(b.curve) << ","
            << csv_number(w.t) << "," << csv_number(w.df) << "," << csv_number(w.p) << ","
            << csv_number(probability_of_improvement(a.finals, b.finals)) << "," << csv_number(poi.lo) << ","
            << csv_number(poi.hi) << "\n";

      const double difference = mean_of(a.finals) - mean_of(b.finals);
      const double sa = sd(a.finals), sb = sd(b.finals);
      const std::size_t na = a.finals.size(), nb = b.finals.size();
      const std::size_t now = std::min(na, nb);
      const bool testable =
          now >= 2 && std::isfinite(sa) && std::isfinite(sb) && sa + sb > 0 && difference != 0;
      const std::uint64_t power_seed = seed_of("power/" + names);
      auto by_welch = [&](std::size_t k) { return welch_power(difference, sa, sb, k); };
      auto by_bootstrap = [&](std::size_t k) {
        return bootstrap_power(a.finals, b.finals, k, std::min(samples, power_bootstrap_samples), power_seed);
      };
      std::string needed_welch, needed_bootstrap;
      double welch_now = nan, bootstrap_now = nan;
      if (testable) {
        welch_now = by_welch(now);
        bootstrap_now = by_bootstrap(now);
        if (const std::size_t k = seeds_for_power(by_welch, power_most_seeds))
          needed_welch = std::to_string(k);
        if (const std::size_t k = seeds_for_power(by_bootstrap, power_most_seeds))
          needed_bootstrap = std::to_string(k);
      }
      power << csv_text(a.figure) << "," << csv_text(a.curve) << "," << csv_text(b.curve) << "," << na << ","
            << nb << "," << csv_number(difference) << "," << csv_number(welch_now) << "," << needed_welch
            << "," << csv_number(bootstrap_now) << "," << needed_bootstrap << "\n";
    }
  out.statistics_csv = stats.str();
  out.pairs_csv = pairs.str();
  out.power_csv = power.str();
  if (scales.empty()) return out;

  // Normalised scores per curve label, one stratum per figure it appears in.
  std::vector<std::string> labels;
  std::map<std::string, std::vector<std::vector<double>>> strata;
  for (const auto& c : curves) {
    const auto scale = std::find_if(scales.begin(), scales.end(),
                                    [&](const FigureScale& s) { return s.figure == c.figure; });
    if (scale == scales.end() || c.finals.empty()) continue;
    if (!strata.count(c.curve)) labels.push_back(c.curve);
    std::vector<double> scores;
    for (double v : c.finals) scores.push_back((v - scale->random) / (scale->reference - scale->random));
    strata[c.curve].push_back(std::move(scores));
  }
  std::ostringstream agg;
  agg << "curve,figures,scores,iqm,iqm_lo,iqm_hi,mean,mean_lo,mean_hi,median,median_lo,median_hi,optimality_"
         "gap,"
         "optimality_gap_lo,optimality_gap_hi\n";
  double lowest = 0, highest = 1;
  for (const auto& [label, s] : strata)
    for (const auto& v : s)
      for (double x : v) lowest = std::min(lowest, x), highest = std::max(highest, x);
  std::vector<double> taus;
  for (int k = 0; k <= 100; ++k) taus.push_back(lowest + (highest - lowest) * k / 100.0);
  for (const auto& label : labels) {
    const auto& s = strata[label];
    std::size_t scores = 0, fewest = std::numeric_limits<std::size_t>::max();
    for (const auto& v : s) scores += v.size(), fewest = std::min(fewest, v.size());
    const bool intervals = fewest >= fewest_for_intervals;
    const Aggregates point = aggregates(s);
    // One stratified bootstrap for every aggregate and the profile: each figure resampled
    // within itself.
    std::vector<std::vector<double>> iqm(1), mean(1), med(1), gap(1), profile(taus.size());
    ProfileSeries series;
    series.curve = label;
    series.tau = taus;
    std::vector<std::vector<double>> sorted = s;
    for (auto& v : sorted) std::sort(v.begin(), v.end());
    for (double tau : taus) series.fraction.push_back(above(sorted, tau));
    Interval ci_iqm{nan, nan}, ci_mean{nan, nan}, ci_median{nan, nan}, ci_gap{nan, nan};
    series.lo.assign(taus.size(), nan);
    series.hi.assign(taus.size(), nan);
    if (intervals) {
      const std::uint64_t seed = seed_of("aggregate/" + label);
      std::vector<std::vector<double>> resample = s;
      for (std::size_t b = 0; b < samples; ++b) {
        for (std::size_t f = 0; f < s.size(); ++f) {
          BootstrapDraws d(seed, b, f);
          for (auto& v : resample[f]) v = s[f][d.index(s[f].size())];
        }
        const Aggregates a = aggregates(resample);
        iqm[0].push_back(a.iqm), mean[0].push_back(a.mean), med[0].push_back(a.median),
            gap[0].push_back(a.gap);
        for (auto& v : resample) std::sort(v.begin(), v.end());
        for (std::size_t t = 0; t < taus.size(); ++t) profile[t].push_back(above(resample, taus[t]));
      }
      auto interval = [](std::vector<double>& v) {
        std::sort(v.begin(), v.end());
        return Interval{quantile_of_sorted(v, 0.025), quantile_of_sorted(v, 0.975)};
      };
      ci_iqm = interval(iqm[0]), ci_mean = interval(mean[0]), ci_median = interval(med[0]),
      ci_gap = interval(gap[0]);
      for (std::size_t t = 0; t < taus.size(); ++t) {
        const Interval band = interval(profile[t]);
        series.lo[t] = band.lo, series.hi[t] = band.hi;
      }
    }
    agg << csv_text(label) << "," << s.size() << "," << scores << "," << csv_number(point.iqm) << ","
        << csv_number(ci_iqm.lo) << "," << csv_number(ci_iqm.hi) << "," << csv_number(point.mean) << ","
        << csv_number(ci_mean.lo) << "," << csv_number(ci_mean.hi) << "," << csv_number(point.median) << ","
        << csv_number(ci_median.lo) << "," << csv_number(ci_median.hi) << "," << csv_number(point.gap) << ","
        << csv_number(ci_gap.lo) << "," << csv_number(ci_gap.hi) << "\n";
    out.profiles.push_back(std::move(series));
  }
  out.aggregate_scores_csv = agg.str();
  return out;
}

}  // namespace pois::campaign
