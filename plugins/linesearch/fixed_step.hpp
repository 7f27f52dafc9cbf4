// Fixed step along the search direction.
#pragma once

#include <pois/optimization.hpp>
#include <pois/params.hpp>

namespace pois::linesearch_plugin {

// x = x0 + step_size n (or step_size n/|n| with normalize = true). One evaluation; if the
// candidate is worse than x0 or not finite, x0 is returned.
class FixedStep final : public StepRule {
 public:
  FixedStep(const Params& params, const Context& context);
  FixedStep(double step_size, bool normalize);
  static ParamSchema schema();

  StepResult step(Surrogate& f, const StepRequest& request) override;

 private:
  double step_size_;
  bool normalize_;
  SurrogatePoint point_;
};

}  // namespace pois::linesearch_plugin
