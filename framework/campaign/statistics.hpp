// Means and confidence intervals reported by eval, sweep and plot, and the statistics of a
// study (statistics.csv, pairs.csv, power.csv, aggregate-scores.csv: study_statistics.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "pois/rng.hpp"

namespace pois::campaign {

// The p-quantile of Student's t distribution with `df` degrees of freedom.
double student_t_quantile(double p, double df);

struct MeanInterval {
  std::size_t n = 0;
  double mean = 0;
  double sd = 0;          // sample standard deviation (n - 1 denominator); NaN for n < 2
  double half_width = 0;  // 95%: t_{0.975, n-1} sd / sqrt(n); NaN for n < 2
};

// The mean of `x` with its 95% Student-t confidence interval.
MeanInterval mean_interval(const std::vector<double>& x);
// The same from n values' mean and sum of squared deviations from it (a pass over data
// that is not kept in memory).
MeanInterval mean_interval(std::size_t n, double mean, double squared_deviations);

// The statistics of a study's final values (Agarwal et al. 2021, "Deep RL at the Edge of
// the Statistical Precipice"; Colas et al. 2018, "How Many Random Seeds?").

// The median (mean of the two middle values for an even count). NaN for no values.
double median(std::vector<double> x);
// The interquartile mean as rliable computes it, scipy.stats.trim_mean(x, 0.25): sorted,
// int(n / 4) values cut from each end, the mean of the rest.
double interquartile_mean(std::vector<double> x);
// The q-quantile (q in [0, 1]) of sorted values, interpolated linearly between the two
// nearest ranks (numpy.percentile's default).
double quantile_of_sorted(const std::vector<double>& sorted, double q);

struct Interval {
  double lo = 0, hi = 0;
};

// The draws of the bootstraps below, fixed so a reader can redo them: resample b (0, 1,
// ...) of stratum s draws its n indices from Rng::derive(seed, b, s, 0), each as
// floor(uniform() * n) (uniform(): the top 53 bits of next() over 2^53).
class BootstrapDraws {
 public:
  BootstrapDraws(std::uint64_t seed, std::size_t resample, std::size_t stratum);
  std::size_t index(std::size_t n);

 private:
  Rng rng_;
};

// 95% percentile-bootstrap interval of stat(x) over `samples` resamples of x (one stratum).
Interval bootstrap_interval(const std::vector<double>& x, double (*stat)(std::vector<double>),
                            std::size_t samples, std::uint64_t seed);

// Welch's unequal-variance t test of mean(a) - mean(b): t, the Welch-Satterthwaite degrees
// of freedom, and the two-sided p value. NaN where a sample has fewer than 2 values or
// both have no spread.
struct Welch {
  double t = 0, df = 0, p = 0;
};
Welch welch_test(const std::vector<double>& a, const std::vector<double>& b);

// P(X > Y) + P(X = Y) / 2 for X drawn from x and Y from y: the Mann-Whitney U statistic over
// |x| |y|.
double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y);
// Its 95% percentile-bootstrap interval (x as stratum 0 and y as stratum 1 of each resample).
Interval probability_of_improvement_interval(const std::vector<double>& x, const std::vector<double>& y,
                                             std::size_t samples, std::uint64_t seed);

// The power of a two-sided Welch test at level 0.05 with n seeds in each group, for a true
// difference of means `difference` and standard deviations sa and sb (noncentral t).
double welch_power(double difference, double sa, double sb, std::size_t n);
// The power found by resampling: the share of `samples` pairs of n-seed resamples of a and b
// whose Welch test rejects at 0.05 (for samples far from normal, where the formula above
// does not hold).
double bootstrap_power(const std::vector<double>& a, const std::vector<double>& b, std::size_t n,
                       std::size_t samples, std::uint64_t seed);
// The fewest seeds per group, from 2 to `most`, that give power 0.8 by `power(n)`; 0 when
// none does. Power grows with n, so this bisects once doubling has passed 0.8.
std::size_t seeds_for_power(const std::function<double(std::size_t)>& power, std::size_t most);

}  // namespace pois::campaign
