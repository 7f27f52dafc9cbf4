// Means and confidence intervals reported by eval, sweep and plot.
#pragma once

#include <cstddef>
#include <vector>

namespace pois::app {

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

}  // namespace pois::app
