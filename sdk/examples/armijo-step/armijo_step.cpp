// A backtracking (Armijo) line search: a step rule for the [step] slot of p-pois, n-pois
// and a-pois (and reinforce and pgpe, which take one step per batch).
//
// The host hands a step rule the direction n = G^-1 g at x0 and its slope b = g^T n,
// where g is the surrogate's gradient and G the metric the algorithm searches in (the
// hyperpolicy's Fisher information with natural_gradient = true, else the identity).
// Since b = n^T G n, a step alpha n has length alpha sqrt(b) in that metric: sizing the
// first trial by a length in the metric, alpha_0 = distance / sqrt(b), makes it
// independent of the scale of the returns (a gradient 100 times larger gives the same
// first trial). Each trial that gains less than a fraction c of the linear prediction
// alpha b is refused and alpha shrinks.
#include <cmath>

#include <pois/pois.hpp>

namespace {

class ArmijoStep final : public pois::StepRule {
 public:
  static pois::ParamSchema schema() {
    return pois::ParamSchema()
        .real("distance", 0.5, "length of the first trial in the direction's metric, alpha_0 sqrt(b)")
        .greater_than(0)
        .real("sufficient_increase", 1e-4, "c: accept when L(x) >= L(x0) + c alpha b")
        .range(0, 1, false, true)
        .real("shrink", 0.5, "alpha is multiplied by this after a refused trial")
        .range(0, 1, true, true)
        .integer("max_trials", 20, "surrogate evaluations per step at most")
        .range(1, 1000);
  }

  ArmijoStep(const pois::Params& p, const pois::Context&)
      : distance_(p.real("distance")),
        c_(p.real("sufficient_increase")),
        shrink_(p.real("shrink")),
        max_trials_(static_cast<int>(p.integer("max_trials"))) {}

  pois::StepResult step(pois::Surrogate& f, const pois::StepRequest& request) override {
    // A result must never be worse than x0: start from "stay".
    pois::StepResult result;
    result.x = request.x0;
    result.value = request.at_x0.value;
    const double b = request.slope;
    if (!(b > 0.0) || !std::isfinite(b)) return result;

    double alpha = distance_ / std::sqrt(b);
    for (int trial = 0; trial < max_trials_; ++trial, alpha *= shrink_) {
      candidate_ = request.x0 + alpha * request.direction;  // reuses candidate_'s storage
      ++result.evaluations;
      // value_only: a trial needs L, not its gradient (the host computes the gradient of
      // the accepted point itself). false means a NaN or infinity at the candidate (the
      // divergence overflowed, say): the host counts it as a rolled-back evaluation, and
      // the rule simply tries a shorter step.
      if (!f.evaluate(candidate_, point_, pois::Derivatives::value_only)) continue;
      if (point_.value >= request.at_x0.value + c_ * alpha * b) {
        result.x = candidate_;
        result.value = point_.value;
        result.step_size = alpha;
        return result;
      }
    }
    return result;  // no trial gained enough: stay at x0 (the offline phase then stops)
  }

 private:
  double distance_, c_, shrink_;
  int max_trials_;
  // Scratch kept between calls, so steps after the first allocate nothing.
  Eigen::VectorXd candidate_;
  pois::SurrogatePoint point_;
};

}  // namespace

POIS_STEP_RULE(armijo, ArmijoStep,
               "Backtracking line search from a first trial of fixed length in the direction's metric")
