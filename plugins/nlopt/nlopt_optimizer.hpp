// The offline phase handed to NLopt (plugin "nlopt", component "optimizer").
//
// Modes (parameter `mode`):
//   "bound"         maximise the surrogate value L(x) (SurrogatePoint::value), unconstrained.
//   "trust-region"  maximise the estimate J(x) (SurrogatePoint::estimate) subject to
//                   d2(x) <= d_max (SurrogatePoint::divergence), given to NLopt as the
//                   inequality constraint fc(x) = d2(x) - d_max <= 0 (NLopt sees d_max
//                   lowered by constraint_tolerance + 1e-9 d_max, so the points it accepts
//                   on the boundary are feasible despite roundoff).
//
// Parameters:
//   algorithm        "lbfgs" (LD_LBFGS), "mma" (LD_MMA), "ccsaq" (LD_CCSAQ), "slsqp" (LD_SLSQP),
//                    "cobyla" (LN_COBYLA), "bobyqa" (LN_BOBYQA), "nelder-mead" (LN_NELDERMEAD).
//                    Only mma, ccsaq, slsqp and cobyla take the trust-region constraint; the
//                    others are refused in that mode (std::invalid_argument).
//   mode             "bound" | "trust-region" (default "bound").
//   d_max            trust-region radius on d2 (> 1, default 1.1); unused in mode "bound".
//   max_evaluations  NLopt maxeval, always set (default 200).
//   xtol_rel, ftol_rel, ftol_abs
//                    NLopt tolerances; 0 disables one, at least one must be positive.
//   constraint_tolerance
//                    NLopt's tolerance on the constraint (default 0). The point returned is
//                    feasible exactly (d2 <= d_max) whatever this tolerance.
//   initial_step     derivative-free methods: initial step in every coordinate (0: NLopt's
//                    heuristic). Ignored by gradient-based methods.
//   max_time         NLopt maxtime in seconds (0: off, the default; runs are then
//                    reproducible).
//   warm_start       trust-region mode (default true): NLopt starts from the natural-gradient
//                    step of the estimate, t n with n = G^-1 dJ (Surrogate::direction) and t
//                    sized so that 1 + t^2 dJ^T n = 1 + (d_max - 1)/2, halved until feasible.
//                    At x0 the divergence is stationary, and SLSQP, which linearises the
//                    constraint there, otherwise jumps far outside and stalls. x0 remains the
//                    fallback.
//
// PhaseLimits: max_iterations, improvement_tolerance and gradient_tolerance are the host's
// settings for step rules; NLopt's own criteria above replace them, except that a phase
// whose starting gradient norm sqrt(g^T n) is below gradient_tolerance (gradient-based
// methods in mode "bound") returns x0 without calling NLopt.
//
// Non-finite points (the surrogate returns false, e.g. d2 overflowing when a target is more
// than sqrt(2) times wider than the behaviour) are rejected, not fatal: gradient-based
// methods are told -inf (objective) / +inf (constraint), derivative-free ones a finite value
// worse than any seen (COBYLA 2.7.1 loops forever on infinities); 20 in a row stop NLopt.
// Rejections are counted in a warning. Other failures (roundoff limited, returned by NLopt or
// thrown by the surrogate as nlopt::roundoff_limited; an exception inside the surrogate,
// caught in the callback, which then calls force_stop; any other NLopt failure) never
// escape: the best point seen inside the callbacks is returned and the failure is named in
// PhaseResult::status and warnings. The result is never worse than x0: in mode "bound" its
// value is >= L(x0); in mode "trust-region" it has d2 <= d_max and an estimate >= J(x0)
// (PhaseResult::value is then the bound L at that point). PhaseResult::iterations counts
// NLopt's objective calls, evaluations the surrogate evaluations (the one-point cache shares
// one evaluation between objective and constraint).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "pois/optimization.hpp"
#include "pois/params.hpp"

namespace pois::nlopt_plugin {

enum class Method { lbfgs, mma, ccsaq, slsqp, cobyla, bobyqa, nelder_mead };
enum class Mode { bound, trust_region };

class NloptOptimizer final : public Optimizer {
 public:
  NloptOptimizer(const Params& params, const Context& context);
  static ParamSchema schema();

  PhaseResult optimize(Surrogate& f, const Eigen::VectorXd& x0, const PhaseLimits& limits) override;

  Method method() const { return method_; }
  Mode mode() const { return mode_; }

 private:
  Method method_;
  Mode mode_;
  double d_max_;
  std::int64_t max_evaluations_;
  double xtol_rel_, ftol_rel_, ftol_abs_;
  double constraint_tolerance_;
  double initial_step_;
  double max_time_;
  bool warm_start_;
};

// Whether the algorithm uses gradients / takes nonlinear inequality constraints.
bool uses_gradient(Method m);
bool takes_constraints(Method m);

}  // namespace pois::nlopt_plugin
