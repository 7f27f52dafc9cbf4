#include "parabolic_line_search.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace pois::linesearch_plugin {

const SettingsSchema<ParabolicSettings>& ParabolicLineSearch::settings() {
  using S = ParabolicSettings;
  static const SettingsSchema<S> schema =
      SettingsSchema<S>()
          .real("eta", &S::eta, "expansion factor of the predicted gain (> 1)")
          .greater_than(1.0)
          .real("tolerance", &S::tolerance, "stop when the gain improves by at most this")
          .at_least(0.0)
          .integer("max_iterations", &S::max_iterations, "surrogate evaluations per step at most")
          .range(1, 1e6);
  return schema;
}

ParabolicLineSearch::ParabolicLineSearch(const Params& params, const Context& /*context*/)
    : ParabolicLineSearch(settings().read(params)) {}

ParabolicLineSearch::ParabolicLineSearch(const ParabolicSettings& s)
    : ParabolicLineSearch(s.eta, s.tolerance, s.max_iterations) {}

ParabolicLineSearch::ParabolicLineSearch(double eta, double tolerance, int max_iterations)
    : eta_(eta), tolerance_(tolerance), max_iterations_(max_iterations) {
  if (!(eta > 1.0)) throw std::invalid_argument("parabolic: eta must be > 1");
  if (max_iterations < 1) throw std::invalid_argument("parabolic: max_iterations must be >= 1");
}

StepResult ParabolicLineSearch::step(Surrogate& f, const StepRequest& request) {
  const double l0 = request.at_x0.value;
  const double b = request.slope;
  const double threshold = (2.0 * eta_ - 1.0) / (2.0 * eta_);
  StepResult result;
  result.x = request.x0;
  result.value = l0;
  if (!(b > 0.0) || !std::isfinite(b) || !std::isfinite(l0)) return result;

  double eps = 1.0, prev = -std::numeric_limits<double>::infinity();
  double best_alpha = 0.0, best_value = l0;
  for (int l = 0; l < max_iterations_; ++l) {
    const double alpha = eps / b;
    candidate_ = request.x0 + alpha * request.direction;
    ++result.evaluations;
    const bool ok = f.evaluate(candidate_, point_, Derivatives::value_only);
    const double gain =
        ok && std::isfinite(point_.value) ? point_.value - l0 : -std::numeric_limits<double>::infinity();
    if (gain <= prev + tolerance_) break;
    prev = gain;
    best_alpha = alpha;
    best_value = point_.value;
    if (gain > eps * threshold)
      eps *= eta_;
    else
      eps = eps * eps / (2.0 * (eps - gain));
  }
  if (prev >= 0.0 && best_alpha != 0.0) {
    result.x = request.x0 + best_alpha * request.direction;
    result.value = best_value;
    result.step_size = best_alpha;
  }
  return result;
}

}  // namespace pois::linesearch_plugin
