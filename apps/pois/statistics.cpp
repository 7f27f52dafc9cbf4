#include "statistics.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

namespace pois::app {

double student_t_quantile(double p, double df) {
  return boost::math::quantile(boost::math::students_t_distribution<double>(df), p);
}

MeanInterval mean_interval(const std::vector<double>& x) {
  double sum = 0;
  for (double v : x) sum += v;
  const double mean = x.empty() ? 0.0 : sum / static_cast<double>(x.size());
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return mean_interval(x.size(), mean, ss);
}

MeanInterval mean_interval(std::size_t n, double mean, double squared_deviations) {
  MeanInterval m;
  m.n = n;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.mean = n == 0 ? nan : mean;
  if (n < 2) {
    m.sd = m.half_width = nan;
    return m;
  }
  m.sd = std::sqrt(squared_deviations / static_cast<double>(n - 1));
  m.half_width =
      student_t_quantile(0.975, static_cast<double>(n - 1)) * m.sd / std::sqrt(static_cast<double>(n));
  return m;
}

}  // namespace pois::app
