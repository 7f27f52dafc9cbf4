// The POIS surrogate objectives (spec section 4): L = J - lambda * penalty.
#pragma once

#include <Eigen/Core>
#include <string_view>
#include "pois/component.hpp"  // POIS_API

namespace pois {

enum class BoundKind {
  plain,    // "J": the estimate alone
  max_d2,   // lambda = max|f| sqrt((1-delta)/delta), penalty sqrt(d2/N)
  std_d2,   // lambda from the sample std of f, penalty sqrt(d2/N)
  max_ess,  // lambda from max|f|, penalty 1/sqrt(ESS)
  std_ess,  // lambda from the std of f, penalty 1/sqrt(ESS)
};

// Manifest names: "J", "max-d2", "std-d2", "max-ess", "std-ess".
POIS_API BoundKind parse_bound(std::string_view name);
POIS_API std::string_view bound_name(BoundKind kind);

// The penalty of one offline phase: lambda is fixed from the batch when the phase starts.
struct POIS_API Bound {
  BoundKind kind = BoundKind::max_d2;
  double lambda = 0.0;
  double episodes = 1.0;  // N

  // lambda = M sqrt((1-delta)/delta), M = max_i |f_i| (max-*) or the sample std of f
  // (std-*, N-1 denominator; 0 when N = 1). `f` are the values the estimator averages
  // (the centred returns when returns are centred).
  static Bound make(BoundKind kind, double delta, const Eigen::Ref<const Eigen::VectorXd>& f);

  bool uses_d2() const { return kind == BoundKind::max_d2 || kind == BoundKind::std_d2; }
  bool uses_ess() const { return kind == BoundKind::max_ess || kind == BoundKind::std_ess; }

  // L from the estimate J, d2 and the ESS (each read only when the bound uses it).
  double value(double estimate, double d2, double ess) const;
  // dL/dd2 and dL/dESS (0 when the bound does not use them).
  double d2_derivative(double d2) const;
  double ess_derivative(double ess) const;
};

}  // namespace pois
