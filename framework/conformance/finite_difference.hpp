// Central finite differences against an analytic gradient, and column comparisons, shared
// by the checks of differentiable components.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/count.hpp"
#include "pois/params.hpp"

namespace pois::conformance {

// Compares `analytic` with central differences of `f` at `x`, over at most
// `max_coordinates` coordinates (evenly spread). Empty when they agree; otherwise the worst
// coordinate. Steps are relative (1e-5 max(1, |x_j|)); the tolerance allows the
// differences' own error.
inline std::optional<std::string> gradient_mismatch(const std::function<double(const Eigen::VectorXd&)>& f,
                                                    const Eigen::VectorXd& x, const Eigen::VectorXd& analytic,
                                                    const std::string& coordinate_name,
                                                    Eigen::Index max_coordinates = 64) {
  if (analytic.size() != x.size())
    return "gradient has " + count(analytic.size(), "entry", "entries") + " for " + std::to_string(x.size()) +
           " parameters";
  const Eigen::Index n = x.size();
  const Eigen::Index stride = n > max_coordinates ? (n + max_coordinates - 1) / max_coordinates : 1;
  const double fx = f(x);
  Eigen::VectorXd probe = x;
  double worst = 0.0, worst_fd = 0.0, scale = 1.0;
  Eigen::Index worst_j = -1;
  std::vector<std::pair<Eigen::Index, double>> fds;
  for (Eigen::Index j = 0; j < n; j += stride) {
    const double h = 1e-5 * std::max(1.0, std::abs(x(j)));
    probe(j) = x(j) + h;
    const double up = f(probe);
    probe(j) = x(j) - h;
    const double down = f(probe);
    probe(j) = x(j);
    const double fd = (up - down) / (2.0 * h);
    fds.emplace_back(j, fd);
    scale = std::max({scale, std::abs(fd), std::abs(analytic(j))});
  }
  for (const auto& [j, fd] : fds) {
    double error = std::abs(analytic(j) - fd);
    if (std::isnan(error)) error = INFINITY;
    if (worst_j < 0 || error > worst) {
      worst = error;
      worst_fd = fd;
      worst_j = j;
    }
  }
  const double tolerance = 1e-5 * scale + 1e-8 * std::abs(fx);
  if (worst_j >= 0 && !(worst <= tolerance))
    return coordinate_name + " " + std::to_string(worst_j) + ": analytic " + format_real(analytic(worst_j)) +
           ", central differences " + format_real(worst_fd) + " (tolerance " + format_real(tolerance) + ")";
  return std::nullopt;
}

// Empty when a and b agree to round-off (relative 1e-12); otherwise the first entry apart.
// `first_column` numbers the columns in the message (for a block of a larger matrix).
inline std::optional<std::string> columns_differ(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                                 Eigen::Index first_column = 0) {
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const double x = a(i, j), y = b(i, j);
      if (x == y || (std::isnan(x) && std::isnan(y))) continue;
      if (!(std::abs(x - y) <= 1e-12 * (1.0 + std::abs(x))))
        return "column " + std::to_string(first_column + j) + ", row " + std::to_string(i) + ": " +
               format_real(x) + " vs " + format_real(y);
    }
  return std::nullopt;
}

inline bool all_finite(const Eigen::MatrixXd& m) {
  return m.array().isFinite().all();
}

}  // namespace pois::conformance
