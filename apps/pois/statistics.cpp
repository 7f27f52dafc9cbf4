#include "statistics.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

namespace pois::app {

double student_t_quantile(double p, double df) {
  return boost::math::quantile(boost::math::students_t_distribution<double>(df), p);
}

MeanInterval mean_interval(const std::vector<double>& x) {
  MeanInterval m;
  m.n = x.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (x.empty()) {
    m.mean = m.sd = m.half_width = nan;
    return m;
  }
  double sum = 0;
  for (double v : x) sum += v;
  m.mean = sum / static_cast<double>(m.n);
  if (m.n < 2) {
    m.sd = m.half_width = nan;
    return m;
  }
  double ss = 0;
  for (double v : x) ss += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(ss / static_cast<double>(m.n - 1));
  m.half_width =
      student_t_quantile(0.975, static_cast<double>(m.n - 1)) * m.sd / std::sqrt(static_cast<double>(m.n));
  return m;
}

}  // namespace pois::app
