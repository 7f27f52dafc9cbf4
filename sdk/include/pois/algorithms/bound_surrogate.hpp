// Host-side base of the POIS surrogates: counts evaluations and non-finite results (the
// rollbacks of IterationReport) and keeps the diagnostics of the last evaluation.
#pragma once

#include <pois/optimization.hpp>
#include "pois/component.hpp"  // POIS_API

namespace pois {

class POIS_API BoundSurrogate : public Surrogate {
 public:
  // Calls compute(); a point with a NaN or infinite value, estimate or requested gradient
  // counts as a failure and evaluate() returns false.
  bool evaluate(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) final;

  int evaluations() const { return evaluations_; }
  int failures() const { return failures_; }
  void reset_counters() { evaluations_ = failures_ = 0; }
  // ESS of the last evaluation's weights; computed only when the bound needs it or
  // diagnostics are on (NaN otherwise), since it costs as much as the estimate.
  double last_ess() const { return last_ess_; }
  void set_diagnostics(bool on) { diagnostics_ = on; }
  // Per episode, the log importance weights of the last evaluation (empty when the
  // surrogate has none).
  virtual const Eigen::VectorXd& last_log_weights() const;

 protected:
  // Fills out.value, out.estimate, out.divergence and the requested gradients, and
  // last_ess_; returns false when something could not be computed.
  virtual bool compute(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) = 0;

  bool diagnostics_ = false;
  double last_ess_ = 0.0;

 private:
  int evaluations_ = 0, failures_ = 0;
};

}  // namespace pois
