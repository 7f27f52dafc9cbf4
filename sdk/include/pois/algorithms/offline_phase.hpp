// The offline optimisation loop (spec section 7), shared by P-POIS and A-POIS.
#pragma once

#include <Eigen/Core>
#include <pois/optimization.hpp>

#include "pois/algorithm.hpp"
#include "pois/algorithms/bound_surrogate.hpp"
#include "pois/component.hpp"  // POIS_API

namespace pois {

// From x0, either repeat { g at x; n = G^-1 g; stop if sqrt(g^T n) < tol; step rule with
// slope b = g^T n; stop if the bound improved by < tol } (step_rule), or hand the whole
// phase to `optimizer`. A candidate whose bound or gradient is NaN/inf is never accepted:
// the phase rolls back to the last good point. Returns the accepted point (x0 when nothing
// better was found) and fills every field of `report`.
POIS_API Eigen::VectorXd run_offline_phase(BoundSurrogate& f, StepRule* step_rule, Optimizer* optimizer,
                                           const Eigen::VectorXd& x0, const PhaseLimits& limits,
                                           IterationReport& report);

}  // namespace pois
