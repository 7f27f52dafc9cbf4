#include "pois/algorithms/offline_phase.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace pois {

namespace {
// The report's numbers at the accepted point x (one extra evaluation, with the ESS).
void describe_accepted_point(BoundSurrogate& f, const Eigen::VectorXd& x, IterationReport& report) {
  SurrogatePoint at;
  f.set_diagnostics(true);
  const bool ok = f.evaluate(x, at, Derivatives::value_only);
  f.set_diagnostics(false);
  if (!ok) return;
  report.bound = at.value;
  report.estimate = at.estimate;
  report.divergence = at.divergence;
  report.ess = f.last_ess();
  report.log_weights = f.last_log_weights();
}
}  // namespace

Eigen::VectorXd run_offline_phase(BoundSurrogate& f, StepRule* step_rule, Optimizer* optimizer,
                                  const Eigen::VectorXd& x0, const PhaseLimits& limits,
                                  IterationReport& report) {
  if ((step_rule == nullptr) == (optimizer == nullptr))
    throw std::invalid_argument("offline phase: exactly one of a step rule and an optimizer is needed");
  f.reset_counters();
  const auto finish = [&](const Eigen::VectorXd& x, double step_sum) {
    describe_accepted_point(f, x, report);
    report.step_size = step_sum;
    report.evaluations = f.evaluations();
    report.rollbacks = f.failures();
    return x;
  };

  SurrogatePoint at, next;
  if (!f.evaluate(x0, at, Derivatives::value_and_gradient)) {
    report.events.push_back("surrogate is not finite at the behavioural parameters; they are kept");
    return finish(x0, 0.0);
  }
  report.bound_start = at.value;
  Eigen::VectorXd direction(x0.size());
  f.direction(x0, at.gradient, direction);
  double slope = at.gradient.dot(direction);
  report.gradient_norm = std::sqrt(std::max(slope, 0.0));

  if (optimizer) {
    PhaseResult result = optimizer->optimize(f, x0, limits);
    report.offline_iterations = result.iterations;
    for (auto& w : result.warnings) report.events.push_back(std::move(w));
    if (!result.status.empty()) report.events.push_back("optimizer: " + result.status);
    Eigen::VectorXd x = x0;
    if (result.x.size() == x0.size() && f.evaluate(result.x, next, Derivatives::value_only) &&
        next.value >= at.value)
      x = result.x;
    else if (result.x.size() != x0.size() || result.x != x0)
      report.events.push_back("optimizer result is not better than the behavioural point; rolled back");
    // Step size as for a step along the direction: |x - x0| / |n0|.
    const double nn = direction.norm();
    return finish(x, nn > 0.0 ? (x - x0).norm() / nn : 0.0);
  }

  step_rule->begin_phase(static_cast<std::size_t>(x0.size()));
  Eigen::VectorXd x = x0;
  double step_sum = 0.0;
  for (int k = 0; k < limits.max_iterations; ++k) {
    if (k > 0) {
      f.direction(x, at.gradient, direction);
      slope = at.gradient.dot(direction);
    }
    if (!std::isfinite(slope) || !direction.allFinite()) {
      report.events.push_back("search direction is not finite; offline phase stopped");
      break;
    }
    if (!(slope > 0.0) || std::sqrt(slope) < limits.gradient_tolerance) break;
    const StepResult step = step_rule->step(f, StepRequest{x, at, direction, slope});
    ++report.offline_iterations;
    const double improvement = step.value - at.value;
    if (step.x.size() != x.size() || !(improvement > 0.0) || step.x == x) break;
    // The gradient for the next iteration; a non-finite one rolls back to x.
    if (!f.evaluate(step.x, next, Derivatives::value_and_gradient)) {
      report.events.push_back("non-finite surrogate at an accepted step; rolled back");
      break;
    }
    x = step.x;
    std::swap(at, next);
    step_sum += step.step_size;
    if (improvement < limits.improvement_tolerance) break;
  }
  return finish(x, step_sum);
}

}  // namespace pois
