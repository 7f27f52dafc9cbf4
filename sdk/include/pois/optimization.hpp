// The offline phase as step rules and optimizers see it: a surrogate objective (the
// bound) that the host implements, one step along a direction, or a whole phase.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "pois/component.hpp"

namespace pois {

// One evaluation of the surrogate L(x) = estimate(x) - penalty(x).
struct SurrogatePoint {
  double value = 0.0;                   // the bound L
  double estimate = 0.0;                // the importance-sampling estimate J
  double divergence = 1.0;              // d_2 (or its estimate) between candidate and behavioural
  Eigen::VectorXd gradient;             // dL/dx (value_and_gradient and up)
  Eigen::VectorXd estimate_gradient;    // dJ/dx (value_gradient_and_parts)
  Eigen::VectorXd divergence_gradient;  // d d_2/dx (value_gradient_and_parts)
};

// What Surrogate::evaluate computes besides value, estimate and divergence (always filled).
enum class Derivatives {
  value_only,                // no gradient: a trial point (line searches, rollback checks)
  value_and_gradient,        // also `gradient` (dL/dx): the start of a step, gradient-based optimizers
  value_gradient_and_parts,  // also `estimate_gradient` and `divergence_gradient` (trust-region constraints)
};

// Implemented by the host; valid during one call of a step rule or optimizer.
class POIS_INTERFACE Surrogate {
 public:
  virtual ~Surrogate() = default;
  virtual std::size_t dimension() const = 0;
  // Returns false when any computed quantity is NaN or infinite.
  virtual bool evaluate(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) = 0;
  // The algorithm's search direction at x for gradient g (plain or natural).
  virtual void direction(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& out) = 0;
};

struct StepRequest {
  const Eigen::VectorXd& x0;
  const SurrogatePoint& at_x0;       // value and gradient at x0
  const Eigen::VectorXd& direction;  // n = G^{-1} g
  double slope;                      // b = g^T n > 0
};

struct StepResult {
  Eigen::VectorXd x;   // never worse than x0
  double value = 0.0;  // L(x)
  int evaluations = 0;
  double step_size = 0.0;  // alpha with x = x0 + alpha n (0: stayed at x0)
};

// One step along a direction: parabolic line search, fixed step, Adam.
class POIS_INTERFACE StepRule : public Component {
 public:
  // Called at the start of each offline phase (stateful rules reset there).
  virtual void begin_phase(std::size_t /*dimension*/) {}
  virtual StepResult step(Surrogate& f, const StepRequest& request) = 0;
  // What later steps depend on (Adam's moments), for the checkpoints of algorithms that
  // keep one rule across batches (reinforce, pgpe); restore(state()) makes later steps
  // identical. Stateless rules keep the defaults.
  virtual Eigen::VectorXd state() const { return {}; }
  virtual void restore(const Eigen::Ref<const Eigen::VectorXd>& /*state*/) {}
};

struct PhaseLimits {
  int max_iterations = 100;
  double gradient_tolerance = 1e-4;
  double improvement_tolerance = 1e-4;
};

struct PhaseResult {
  Eigen::VectorXd x;  // best feasible point found, never worse than x0
  double value = 0.0;
  int iterations = 0;
  int evaluations = 0;
  std::string status;                 // e.g. "xtol reached", "roundoff limited"
  std::vector<std::string> warnings;  // reported in the run's events
};

// Owns the whole offline phase (NLopt).
class POIS_INTERFACE Optimizer : public Component {
 public:
  virtual PhaseResult optimize(Surrogate& f, const Eigen::VectorXd& x0, const PhaseLimits& limits) = 0;
};

}  // namespace pois
