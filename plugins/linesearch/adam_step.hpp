// Adam (Kingma and Ba) applied to the search direction, one update per offline iteration.
#pragma once

#include <pois/optimization.hpp>
#include <pois/params.hpp>
#include <pois/settings.hpp>

namespace pois::linesearch_plugin {

// The direction n (an ascent direction) plays the role of Adam's gradient; the moment
// estimates live for one offline phase and are reset by begin_phase() (an algorithm that
// never calls it between batches keeps them across batches and checkpoints state()). One evaluation per
// step; a candidate worse than x0 (or not finite) is refused and x0 returned (the moments
// keep the update, so the next step differs). step_size reports |x - x0| / |n|.
struct AdamStepSettings {
  double learning_rate = 0.01;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

class AdamStep final : public StepRule {
 public:
  AdamStep(const Params& params, const Context& context);
  explicit AdamStep(const AdamStepSettings& settings);
  AdamStep(double learning_rate, double beta1, double beta2, double epsilon);
  static const SettingsSchema<AdamStepSettings>& settings();
  static ParamSchema schema() { return settings().params(); }

  void begin_phase(std::size_t dimension) override;
  StepResult step(Surrogate& f, const StepRequest& request) override;
  // [t; m; v] (empty before the first phase).
  Eigen::VectorXd state() const override;
  void restore(const Eigen::Ref<const Eigen::VectorXd>& state) override;

 private:
  double learning_rate_, beta1_, beta2_, epsilon_;
  Eigen::VectorXd m_, v_;
  int t_ = 0;
  SurrogatePoint point_;
};

}  // namespace pois::linesearch_plugin
