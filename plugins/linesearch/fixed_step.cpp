#include "fixed_step.hpp"

#include <cmath>

namespace pois::linesearch_plugin {

ParamSchema FixedStep::schema() {
  return ParamSchema()
      .real("step_size", 0.01, "alpha in x = x0 + alpha n")
      .greater_than(0.0)
      .boolean("normalize", false, "divide the direction by its Euclidean norm first");
}

FixedStep::FixedStep(const Params& params, const Context& /*context*/)
    : FixedStep(params.real("step_size"), params.boolean("normalize")) {}

FixedStep::FixedStep(double step_size, bool normalize) : step_size_(step_size), normalize_(normalize) {}

StepResult FixedStep::step(Surrogate& f, const StepRequest& request) {
  StepResult result;
  result.x = request.x0;
  result.value = request.at_x0.value;
  double alpha = step_size_;
  if (normalize_) {
    const double norm = request.direction.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return result;
    alpha /= norm;
  }
  Eigen::VectorXd candidate = request.x0 + alpha * request.direction;
  result.evaluations = 1;
  if (f.evaluate(candidate, point_, Derivatives::value_only) && std::isfinite(point_.value) &&
      point_.value >= request.at_x0.value) {
    result.x = std::move(candidate);
    result.value = point_.value;
    result.step_size = alpha;
  }
  return result;
}

}  // namespace pois::linesearch_plugin
