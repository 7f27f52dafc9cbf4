// The vectorised tanh of the deep networks: its stated error bound (1.5 ulp) against long
// double tanhl over a dense grid and over random doubles of every magnitude, the special
// values, saturation, symmetry and lane independence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <pois/rng.hpp>
#include <vector>

#include "vector_tanh.hpp"

namespace {

using Packet = Eigen::internal::packet_traits<double>::type;
constexpr int lanes = Eigen::internal::packet_traits<double>::size;

// vector_tanh on every value (in packets; a short tail is padded with zeros).
std::vector<double> tanh_all(const std::vector<double>& x) {
  std::vector<double> in(x), out((x.size() + lanes - 1) / lanes * lanes);
  in.resize(out.size(), 0.0);
  for (std::size_t i = 0; i < in.size(); i += lanes)
    Eigen::internal::pstoreu(&out[i],
                             pois::gaussian_plugin::vector_tanh(Eigen::internal::ploadu<Packet>(&in[i])));
  out.resize(x.size());
  return out;
}

// |y - tanh(x)| in units in the last place of the exact value (tanhl, 64-bit mantissa).
double ulp_error(double x, double y) {
  const long double exact = tanhl(static_cast<long double>(x));
  if (exact == 0.0L) return y == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  const int e = std::max(ilogbl(exact), std::numeric_limits<double>::min_exponent - 1);
  const long double ulp = ldexpl(1.0L, e - (std::numeric_limits<double>::digits - 1));
  return static_cast<double>(fabsl(static_cast<long double>(y) - exact) / ulp);
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

constexpr double bound_ulp = 1.5;

TEST(VectorTanh, WithinOneAndAHalfUlpOnADenseGrid) {
  std::vector<double> x;
  const int n = 4'000'000;
  for (int i = 0; i < n; ++i) x.push_back(-20.0 + 40.0 * (i + 0.5) / n);
  // Both sides of the branch point and of the saturation clamp, ulp by ulp.
  for (double c : {0.625, -0.625, 20.0, 19.0}) {
    double v = c;
    for (int i = 0; i < 1000; ++i) v = std::nextafter(v, 0.0);
    for (int i = 0; i < 2000; ++i, v = std::nextafter(v, 2.0 * c)) x.push_back(v);
  }
  const std::vector<double> y = tanh_all(x);
  double worst = 0.0, at = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = ulp_error(x[i], y[i]);
    if (e > worst) worst = e, at = x[i];
  }
  EXPECT_LE(worst, bound_ulp) << "at x = " << at;
  std::printf("vector_tanh: max error %.3f ulp over %zu grid points (at x = %.17g)\n", worst, x.size(), at);
}

TEST(VectorTanh, WithinOneAndAHalfUlpOnRandomDoublesOfEveryMagnitude) {
  pois::Rng rng(7);
  std::vector<double> x;
  for (int i = 0; i < 1'000'000; ++i) {
    // Uniform over the bit patterns of finite doubles: every exponent equally often.
    std::uint64_t bits = rng.next() & ~(std::uint64_t{1} << 63);
    if ((bits >> 52) == 0x7ff) bits &= ~(std::uint64_t{1} << 62);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    x.push_back(i % 2 ? v : -v);
  }
  const std::vector<double> y = tanh_all(x);
  double worst = 0.0, at = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = ulp_error(x[i], y[i]);
    if (e > worst) worst = e, at = x[i];
  }
  EXPECT_LE(worst, bound_ulp) << "at x = " << at;
}

TEST(VectorTanh, SpecialValuesAndSaturation) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double tiny = std::numeric_limits<double>::denorm_min(), small = std::numeric_limits<double>::min();
  const std::vector<double> x = {
      0.0,   -0.0,   inf,  -inf,  nan,  -nan,  tiny,   -tiny,
      small, 1e-200, 19.1, -19.1, 25.0, 710.0, -1e300, std::numeric_limits<double>::max()};
  const std::vector<double> y = tanh_all(x);
  EXPECT_TRUE(same_bits(y[0], 0.0));
  EXPECT_TRUE(same_bits(y[1], -0.0));
  EXPECT_EQ(y[2], 1.0);
  EXPECT_EQ(y[3], -1.0);
  EXPECT_TRUE(std::isnan(y[4]));
  EXPECT_TRUE(std::isnan(y[5]));
  for (int i = 6; i < 10; ++i)
    EXPECT_TRUE(same_bits(y[static_cast<std::size_t>(i)], x[static_cast<std::size_t>(i)]));
  for (std::size_t i = 10; i < x.size(); ++i) EXPECT_EQ(y[i], std::copysign(1.0, x[i])) << x[i];
}

TEST(VectorTanh, OddAndTheSameInEveryLane) {
  pois::Rng rng(8);
  std::vector<double> x;
  for (int i = 0; i < 10'000; ++i) x.push_back(rng.normal() * 3.0);
  std::vector<double> neg(x);
  for (double& v : neg) v = -v;
  const std::vector<double> y = tanh_all(x), yn = tanh_all(neg);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_TRUE(same_bits(yn[i], -y[i])) << x[i];
  // Each value at every lane position, among other values.
  for (std::size_t i = 0; i < 100; ++i)
    for (int shift = 1; shift < lanes; ++shift) {
      std::vector<double> moved(x.begin() + static_cast<std::ptrdiff_t>(i),
                                x.begin() + static_cast<std::ptrdiff_t>(i + lanes));
      std::rotate(moved.begin(), moved.begin() + shift, moved.end());
      const std::vector<double> ym = tanh_all(moved);
      for (int k = 0; k < lanes; ++k)
        EXPECT_TRUE(same_bits(ym[static_cast<std::size_t>((k + lanes - shift) % lanes)],
                              y[i + static_cast<std::size_t>(k)]));
    }
}

}  // namespace
