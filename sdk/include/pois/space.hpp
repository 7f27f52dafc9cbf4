// Box-shaped observation and action spaces.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>

namespace pois {

struct Box {
  Eigen::VectorXd low, high;

  std::size_t dim() const { return static_cast<std::size_t>(low.size()); }
  static Box unbounded(std::size_t n) {
    const double inf = std::numeric_limits<double>::infinity();
    return {Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), -inf),
            Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), inf)};
  }
  static Box symmetric(std::size_t n, double limit) {
    return {Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), -limit),
            Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), limit)};
  }
};

}  // namespace pois
