#include "pois/algorithms/bound_surrogate.hpp"

#include <cmath>

namespace pois {

const Eigen::VectorXd& BoundSurrogate::last_log_weights() const {
  static const Eigen::VectorXd none;
  return none;
}

bool BoundSurrogate::evaluate(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) {
  ++evaluations_;
  bool ok = compute(x, out, what) && std::isfinite(out.value) && std::isfinite(out.estimate);
  if (ok && what != Derivatives::value_only) ok = out.gradient.allFinite();
  if (ok && what == Derivatives::value_gradient_and_parts)
    ok = out.estimate_gradient.allFinite() && out.divergence_gradient.allFinite();
  if (!ok) ++failures_;
  return ok;
}

}  // namespace pois
