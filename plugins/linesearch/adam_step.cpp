#include "adam_step.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pois::linesearch_plugin {

const SettingsSchema<AdamStepSettings>& AdamStep::settings() {
  using S = AdamStepSettings;
  static const SettingsSchema<S> schema =
      SettingsSchema<S>()
          .real("learning_rate", &S::learning_rate, "Adam step size")
          .greater_than(0.0)
          .real("beta1", &S::beta1, "decay of the first-moment estimate")
          .range(0.0, 1.0, false, true)
          .real("beta2", &S::beta2, "decay of the second-moment estimate")
          .range(0.0, 1.0, false, true)
          .real("epsilon", &S::epsilon, "added to the root of the second moment")
          .greater_than(0.0);
  return schema;
}

AdamStep::AdamStep(const Params& params, const Context& /*context*/) : AdamStep(settings().read(params)) {}

AdamStep::AdamStep(const AdamStepSettings& s) : AdamStep(s.learning_rate, s.beta1, s.beta2, s.epsilon) {}

AdamStep::AdamStep(double learning_rate, double beta1, double beta2, double epsilon)
    : learning_rate_(learning_rate), beta1_(beta1), beta2_(beta2), epsilon_(epsilon) {}

void AdamStep::begin_phase(std::size_t dimension) {
  m_.setZero(static_cast<Eigen::Index>(dimension));
  v_.setZero(static_cast<Eigen::Index>(dimension));
  t_ = 0;
}

StepResult AdamStep::step(Surrogate& f, const StepRequest& request) {
  const Eigen::VectorXd& n = request.direction;
  if (m_.size() != n.size()) begin_phase(static_cast<std::size_t>(n.size()));
  ++t_;
  m_ = beta1_ * m_ + (1.0 - beta1_) * n;
  v_ = beta2_ * v_ + (1.0 - beta2_) * n.cwiseAbs2();
  const double c1 = 1.0 - std::pow(beta1_, t_), c2 = 1.0 - std::pow(beta2_, t_);
  Eigen::VectorXd candidate =
      request.x0 + learning_rate_ * ((m_ / c1).array() / ((v_ / c2).array().sqrt() + epsilon_)).matrix();

  StepResult result;
  result.x = request.x0;
  result.value = request.at_x0.value;
  result.evaluations = 1;
  if (f.evaluate(candidate, point_, Derivatives::value_only) && std::isfinite(point_.value) &&
      point_.value >= request.at_x0.value) {
    const double nn = n.norm();
    result.step_size = nn > 0.0 ? (candidate - request.x0).norm() / nn : 0.0;
    result.x = std::move(candidate);
    result.value = point_.value;
  }
  return result;
}

Eigen::VectorXd AdamStep::state() const {
  Eigen::VectorXd s(1 + m_.size() + v_.size());
  s(0) = t_;
  s.segment(1, m_.size()) = m_;
  s.tail(v_.size()) = v_;
  return s;
}

void AdamStep::restore(const Eigen::Ref<const Eigen::VectorXd>& state) {
  if (state.size() < 1 || state.size() % 2 != 1)
    throw std::invalid_argument("adam: a state is [t; m; v] (odd length), got " +
                                std::to_string(state.size()) + " values");
  const Eigen::Index d = (state.size() - 1) / 2;
  t_ = static_cast<int>(state(0));
  m_ = state.segment(1, d);
  v_ = state.tail(d);
}

}  // namespace pois::linesearch_plugin
