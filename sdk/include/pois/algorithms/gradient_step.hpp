// One ascent step of a policy-gradient method through the [step] slot. The step rule sees
// the first-order model L(x) = g^T (x - x0) of the expected return around the behavioural
// point (0 there, its gradient g everywhere), the direction n = g and its slope g^T g, as
// POIS's offline phase hands it the bound. A fixed step is then always taken; Adam's
// candidate is refused (x0 kept) only when it points downhill on g.
#pragma once

#include <Eigen/Core>
#include <pois/optimization.hpp>

#include "pois/algorithm.hpp"
#include "pois/component.hpp"  // POIS_API

namespace pois {

// Returns the new point; fills step_size, gradient_norm (|g|), evaluations, and
// offline_iterations (1 when it moved) in `report`. A non-finite g leaves x0 unchanged
// and is counted as a rollback.
POIS_API Eigen::VectorXd gradient_step(StepRule& rule, const Eigen::VectorXd& x0, const Eigen::VectorXd& g,
                                       IterationReport& report);

}  // namespace pois
