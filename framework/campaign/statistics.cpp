#include "campaign/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/non_central_t.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

namespace pois::campaign {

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

}  // namespace pois::campaign

namespace pois::campaign {

double median(std::vector<double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : (x[n / 2 - 1] + x[n / 2]) / 2;
}

double interquartile_mean(std::vector<double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(x.begin(), x.end());
  const std::size_t cut = x.size() / 4;  // scipy's int(0.25 * n)
  double sum = 0;
  for (std::size_t i = cut; i < x.size() - cut; ++i) sum += x[i];
  return sum / static_cast<double>(x.size() - 2 * cut);
}

double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double at = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (at - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

BootstrapDraws::BootstrapDraws(std::uint64_t seed, std::size_t resample, std::size_t stratum)
    : rng_(Rng::derive(seed, resample, stratum, 0)) {}

std::size_t BootstrapDraws::index(std::size_t n) {
  return std::min(static_cast<std::size_t>(rng_.uniform() * static_cast<double>(n)), n - 1);
}

Interval bootstrap_interval(const std::vector<double>& x, double (*stat)(std::vector<double>),
                            std::size_t samples, std::uint64_t seed) {
  std::vector<double> values(samples), resample(x.size());
  for (std::size_t b = 0; b < samples; ++b) {
    BootstrapDraws d(seed, b, 0);
    for (auto& v : resample) v = x[d.index(x.size())];
    values[b] = stat(resample);
  }
  std::sort(values.begin(), values.end());
  return {quantile_of_sorted(values, 0.025), quantile_of_sorted(values, 0.975)};
}

namespace {

struct Moments {
  double n = 0, mean = 0, var = 0;  // var: sample variance (n - 1)
};

Moments moments(const std::vector<double>& x) {
  Moments m;
  m.n = static_cast<double>(x.size());
  for (double v : x) m.mean += v;
  m.mean /= m.n;
  for (double v : x) m.var += (v - m.mean) * (v - m.mean);
  m.var /= m.n - 1;
  return m;
}

Welch welch_from(const Moments& a, const Moments& b) {
  Welch w;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double va = a.var / a.n, vb = b.var / b.n;
  if (a.n < 2 || b.n < 2 || !(va + vb > 0)) return {nan, nan, nan};
  w.t = (a.mean - b.mean) / std::sqrt(va + vb);
  w.df = (va + vb) * (va + vb) / (va * va / (a.n - 1) + vb * vb / (b.n - 1));
  w.p = 2 * boost::math::cdf(
                boost::math::complement(boost::math::students_t_distribution<double>(w.df), std::fabs(w.t)));
  return w;
}

}  // namespace

Welch welch_test(const std::vector<double>& a, const std::vector<double>& b) {
  return welch_from(moments(a), moments(b));
}

double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y) {
  double u = 0;
  for (double a : x)
    for (double b : y) u += a > b ? 1.0 : a == b ? 0.5 : 0.0;
  return u / (static_cast<double>(x.size()) * static_cast<double>(y.size()));
}

Interval probability_of_improvement_interval(const std::vector<double>& x, const std::vector<double>& y,
                                             std::size_t samples, std::uint64_t seed) {
  std::vector<double> values(samples), rx(x.size()), ry(y.size());
  for (std::size_t b = 0; b < samples; ++b) {
    BootstrapDraws dx(seed, b, 0), dy(seed, b, 1);
    for (auto& v : rx) v = x[dx.index(x.size())];
    for (auto& v : ry) v = y[dy.index(y.size())];
    values[b] = probability_of_improvement(rx, ry);
  }
  std::sort(values.begin(), values.end());
  return {quantile_of_sorted(values, 0.025), quantile_of_sorted(values, 0.975)};
}

double welch_power(double difference, double sa, double sb, std::size_t n) {
  const double k = static_cast<double>(n);
  const double va = sa * sa / k, vb = sb * sb / k;
  if (n < 2 || !(va + vb > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double df = (va + vb) * (va + vb) / (va * va / (k - 1) + vb * vb / (k - 1));
  const double critical = student_t_quantile(0.975, df);
  const double delta = std::fabs(difference) / std::sqrt(va + vb);
  const boost::math::non_central_t_distribution<double> t(df, delta);
  return boost::math::cdf(boost::math::complement(t, critical)) + boost::math::cdf(t, -critical);
}

double bootstrap_power(const std::vector<double>& a, const std::vector<double>& b, std::size_t n,
                       std::size_t samples, std::uint64_t seed) {
  std::size_t rejected = 0;
  std::vector<double> ra(n), rb(n);
  for (std::size_t s = 0; s < samples; ++s) {
    BootstrapDraws da(seed, s, 0), db(seed, s, 1);
    for (auto& v : ra) v = a[da.index(a.size())];
    for (auto& v : rb) v = b[db.index(b.size())];
    const Welch w = welch_test(ra, rb);
    rejected += w.p < 0.05;  // NaN (no spread in either resample) does not reject
  }
  return static_cast<double>(rejected) / static_cast<double>(samples);
}

std::size_t seeds_for_power(const std::function<double(std::size_t)>& power, std::size_t most) {
  std::size_t low = 1, high = 2;  // power(low) < 0.8 (or untested), power(high) tested next
  while (high <= most && !(power(high) >= 0.8)) low = high, high *= 2;
  if (high > most) {
    if (low == most || !(power(most) >= 0.8)) return 0;
    high = most;
  }
  while (high - low > 1) {
    const std::size_t mid = low + (high - low) / 2;
    (power(mid) >= 0.8 ? high : low) = mid;
  }
  return high;
}

}  // namespace pois::campaign
