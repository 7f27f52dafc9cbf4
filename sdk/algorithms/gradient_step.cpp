#include "pois/algorithms/gradient_step.hpp"

#include <cmath>

namespace pois {

namespace {

class LinearModel final : public Surrogate {
 public:
  LinearModel(const Eigen::VectorXd& x0, const Eigen::VectorXd& g) : x0_(x0), g_(g) {}
  std::size_t dimension() const override { return static_cast<std::size_t>(x0_.size()); }
  bool evaluate(const Eigen::VectorXd& x, SurrogatePoint& out, Derivatives what) override {
    out.value = g_.dot(x - x0_);
    out.estimate = out.value;
    out.divergence = 1.0;
    if (what != Derivatives::value_only) out.gradient = g_;
    if (what == Derivatives::value_gradient_and_parts) {
      out.estimate_gradient = g_;
      out.divergence_gradient.setZero(g_.size());
    }
    return std::isfinite(out.value);
  }
  void direction(const Eigen::VectorXd&, const Eigen::VectorXd& g, Eigen::VectorXd& out) override { out = g; }

 private:
  const Eigen::VectorXd& x0_;
  const Eigen::VectorXd& g_;
};

}  // namespace

Eigen::VectorXd gradient_step(StepRule& rule, const Eigen::VectorXd& x0, const Eigen::VectorXd& g,
                              IterationReport& report) {
  report.gradient_norm = g.norm();
  report.step_size = 0.0;
  if (!g.allFinite()) {
    ++report.rollbacks;
    report.events.push_back("non-finite gradient estimate; parameters unchanged");
    return x0;
  }
  LinearModel model(x0, g);
  SurrogatePoint at_x0;
  model.evaluate(x0, at_x0, Derivatives::value_and_gradient);
  const StepRequest request{x0, at_x0, g, g.squaredNorm()};
  StepResult result = rule.step(model, request);
  report.evaluations = result.evaluations;
  report.step_size = result.step_size;
  if (!result.x.allFinite()) {
    ++report.rollbacks;
    return x0;
  }
  report.offline_iterations = result.step_size > 0.0 ? 1 : 0;
  return result.x;
}

}  // namespace pois
