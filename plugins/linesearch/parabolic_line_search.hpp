// Parabolic line search (spec section 8, thesis Algorithm 3 with the derived threshold).
#pragma once

#include <pois/optimization.hpp>
#include <pois/params.hpp>
#include <pois/settings.hpp>

namespace pois::linesearch_plugin {

struct ParabolicSettings {
  double eta = 2.0;
  double tolerance = 1e-4;
  int max_iterations = 30;
};

// Models L(x0 + alpha n) as a concave parabola with slope b = g^T n at 0; a step
// alpha = eps / b has first-order predicted gain eps. Starting from eps = 1: expand by
// eta while the realised gain D exceeds eps (2 eta - 1)/(2 eta), otherwise jump to the
// parabola's vertex eps^2 / (2 (eps - D)); stop when D improves by <= tolerance. A point
// that evaluates to NaN/inf counts as D = -inf. Never returns a point worse than x0.
class ParabolicLineSearch final : public StepRule {
 public:
  ParabolicLineSearch(const Params& params, const Context& context);
  explicit ParabolicLineSearch(const ParabolicSettings& settings);
  ParabolicLineSearch(double eta, double tolerance, int max_iterations);
  static const SettingsSchema<ParabolicSettings>& settings();
  static ParamSchema schema() { return settings().params(); }

  StepResult step(Surrogate& f, const StepRequest& request) override;

 private:
  double eta_, tolerance_;
  int max_iterations_;
  Eigen::VectorXd candidate_;
  SurrogatePoint point_;
};

}  // namespace pois::linesearch_plugin
