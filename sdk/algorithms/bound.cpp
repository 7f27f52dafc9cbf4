#include "pois/algorithms/bound.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pois {

BoundKind parse_bound(std::string_view name) {
  if (name == "J") return BoundKind::plain;
  if (name == "max-d2") return BoundKind::max_d2;
  if (name == "std-d2") return BoundKind::std_d2;
  if (name == "max-ess") return BoundKind::max_ess;
  if (name == "std-ess") return BoundKind::std_ess;
  throw std::invalid_argument("unknown bound '" + std::string(name) +
                              "' (expected J, max-d2, std-d2, max-ess or std-ess)");
}

std::string_view bound_name(BoundKind kind) {
  switch (kind) {
    case BoundKind::plain:
      return "J";
    case BoundKind::max_d2:
      return "max-d2";
    case BoundKind::std_d2:
      return "std-d2";
    case BoundKind::max_ess:
      return "max-ess";
    case BoundKind::std_ess:
      return "std-ess";
  }
  return "?";
}

Bound Bound::make(BoundKind kind, double delta, const Eigen::Ref<const Eigen::VectorXd>& f) {
  Bound b;
  b.kind = kind;
  b.episodes = static_cast<double>(f.size() > 0 ? f.size() : 1);
  if (kind == BoundKind::plain) return b;
  double m = 0.0;
  if (kind == BoundKind::max_d2 || kind == BoundKind::max_ess) {
    m = f.size() > 0 ? f.cwiseAbs().maxCoeff() : 0.0;
  } else if (f.size() > 1) {
    const double mean = f.mean();
    m = std::sqrt((f.array() - mean).square().sum() / static_cast<double>(f.size() - 1));
  }
  b.lambda = m * std::sqrt((1.0 - delta) / delta);
  return b;
}

double Bound::value(double estimate, double d2, double ess) const {
  if (uses_d2()) return estimate - lambda * std::sqrt(d2 / episodes);
  if (uses_ess()) return estimate - lambda / std::sqrt(ess);
  return estimate;
}

double Bound::d2_derivative(double d2) const {
  return uses_d2() ? -lambda / (2.0 * std::sqrt(d2 * episodes)) : 0.0;
}

double Bound::ess_derivative(double ess) const {
  return uses_ess() ? 0.5 * lambda / (ess * std::sqrt(ess)) : 0.0;
}

}  // namespace pois
