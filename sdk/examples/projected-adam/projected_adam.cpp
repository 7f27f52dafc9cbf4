// Adam ascent on the surrogate, projected onto a box around the behavioural parameters:
// an optimizer for the [step] slot of p-pois, n-pois and a-pois.
//
// Unlike a step rule, which the host calls once per step along the direction it computed,
// an optimizer owns the whole offline phase: it gets the surrogate L (the bound), the
// behavioural parameters x0 and the phase's limits, and returns its best point. The host
// evaluates that point once more and keeps x0 unless the result is at least as good.
//
// The box |x - x0|_inf <= radius keeps the target near the behavioural distribution,
// where the importance weights of the batch still say something; the bound's divergence
// penalty does the same more softly.
#include <algorithm>
#include <cmath>
#include <string>

#include <pois/pois.hpp>

namespace {

class ProjectedAdam final : public pois::Optimizer {
 public:
  static pois::ParamSchema schema() {
    return pois::ParamSchema()
        .real("learning_rate", 0.02, "Adam's step size (in parameter units)")
        .greater_than(0)
        .real("radius", 1.0, "each coordinate stays within radius of the behavioural parameters")
        .greater_than(0)
        .allow_infinite()
        .real("beta1", 0.9, "decay of the first moment")
        .range(0, 1, false, true)
        .real("beta2", 0.999, "decay of the second moment")
        .range(0, 1, false, true)
        .real("epsilon", 1e-8, "added to the root of the second moment")
        .greater_than(0);
  }
  ProjectedAdam(const pois::Params& p, const pois::Context&)
      : rate_(p.real("learning_rate")),
        radius_(p.real("radius")),
        beta1_(p.real("beta1")),
        beta2_(p.real("beta2")),
        epsilon_(p.real("epsilon")) {}

  pois::PhaseResult optimize(pois::Surrogate& f, const Eigen::VectorXd& x0,
                             const pois::PhaseLimits& limits) override {
    pois::PhaseResult result;
    result.x = x0;
    // The gradient at x0. A surrogate that is not finite there leaves x0 as the result.
    ++result.evaluations;
    if (!f.evaluate(x0, at_, pois::Derivatives::value_and_gradient)) {
      result.status = "not finite at x0";
      return result;
    }
    result.value = at_.value;
    const Eigen::Index n = x0.size();
    m_.setZero(n);
    v_.setZero(n);
    x_ = x0;
    double rate = rate_, previous = at_.value;
    int rejected = 0;
    result.status = "max_iterations reached";
    for (int k = 1; k <= limits.max_iterations; ++k) {
      result.iterations = k;
      if (at_.gradient.norm() < limits.gradient_tolerance) {
        result.status = "gradient below tolerance";
        break;
      }
      // Adam's moments with bias correction; + because the surrogate is maximised.
      m_ = beta1_ * m_ + (1.0 - beta1_) * at_.gradient;
      v_ = beta2_ * v_ + (1.0 - beta2_) * at_.gradient.cwiseAbs2();
      const double c1 = 1.0 - std::pow(beta1_, k), c2 = 1.0 - std::pow(beta2_, k);
      trial_ = (x_.array() + rate * (m_.array() / c1) / ((v_.array() / c2).sqrt() + epsilon_)).matrix();
      // Projection onto the box around x0.
      trial_ = trial_.array().max(x0.array() - radius_).min(x0.array() + radius_).matrix();
      ++result.evaluations;
      if (!f.evaluate(trial_, next_, pois::Derivatives::value_and_gradient)) {
        // NaN or infinity at the trial (the host counts a rollback): stay, halve the rate.
        rate *= 0.5;
        ++rejected;
        continue;
      }
      x_ = trial_;
      std::swap(at_, next_);
      if (at_.value > result.value) {  // the best point so far is the result
        result.x = x_;
        result.value = at_.value;
      }
      if (std::abs(at_.value - previous) < limits.improvement_tolerance) {
        result.status = "improvement below tolerance";
        break;
      }
      previous = at_.value;
    }
    // Warnings go to the run's events.jsonl.
    if (rejected > 0)
      result.warnings.push_back("projected-adam: " + std::to_string(rejected) +
                                " non-finite trial(s); the learning rate was halved each time");
    return result;
  }

 private:
  double rate_, radius_, beta1_, beta2_, epsilon_;
  Eigen::VectorXd m_, v_, x_, trial_;
  pois::SurrogatePoint at_, next_;
};

}  // namespace

POIS_OPTIMIZER(projected_adam, ProjectedAdam,
               "Adam ascent on the surrogate within a box around the behavioural parameters")
