// Components for the loader and manifest tests: a small real task, and components that
// fail in each way the host must survive.
#include <stdexcept>

#include "pois/pois.hpp"

namespace {

// x' = x + 0.1 a, reward -x^2, terminal when |x| > limit.
struct Walk {
  static pois::ParamSchema schema() {
    return pois::ParamSchema()
        .real("start", 1.0, "initial position")
        .range(-5, 5)
        .real("limit", 10.0, "episode ends beyond |x| = limit")
        .greater_than(0);
  }
  explicit Walk(const pois::Params& p) : start(p.real("start")), limit(p.real("limit")) {}
  pois::Box observation_space() const { return pois::Box::unbounded(1); }
  pois::Box action_space() const { return pois::Box::symmetric(1, 1.0); }
  void reset(pois::Rng& rng, double* obs) {
    x = start + 0.01 * rng.uniform(-1, 1);
    obs[0] = x;
  }
  pois::Transition step(const double* a, pois::Rng&, double* obs) {
    x += 0.1 * a[0];
    obs[0] = x;
    return {-x * x, std::abs(x) > limit};
  }
  double start, limit, x = 0;
};

// Throws from step() once `after` steps have been taken.
struct ThrowingTask {
  static pois::ParamSchema schema() {
    return pois::ParamSchema().integer("after", 0, "steps before step() throws").at_least(0);
  }
  explicit ThrowingTask(const pois::Params& p) : after(p.integer("after")) {}
  pois::Box observation_space() const { return pois::Box::unbounded(1); }
  pois::Box action_space() const { return pois::Box::symmetric(1, 1.0); }
  void reset(pois::Rng&, double* obs) { obs[0] = 0; }
  pois::Transition step(const double*, pois::Rng&, double* obs) {
    if (steps++ >= after) throw std::runtime_error("boom in step");
    obs[0] = 0;
    return {0.0, false};
  }
  std::int64_t after, steps = 0;
};

// Refuses every construction.
class RefusingController final : public pois::Controller {
 public:
  static pois::ParamSchema schema() { return pois::ParamSchema().real("gain", 1.0, "unused"); }
  RefusingController(const pois::Params&, const pois::Context&) {
    throw std::invalid_argument("this controller refuses to be built");
  }
  std::size_t parameter_count() const override { return 0; }
  Eigen::VectorXd initial_parameters(pois::Rng&) const override { return {}; }
  void act(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::MatrixXd>&,
           Eigen::Ref<Eigen::MatrixXd>) override {}
};

// Counts live instances, so tests can watch objects and library lifetimes.
int live_gains = 0;

class GainController final : public pois::Controller {
 public:
  static pois::ParamSchema schema() {
    return pois::ParamSchema().real("gain", -1.0, "a = gain * theta_0 * s");
  }
  GainController(const pois::Params& p, const pois::Context& c)
      : gain_(p.real("gain")), obs_(c.observation_space.dim()) {
    ++live_gains;
  }
  ~GainController() override { --live_gains; }
  std::size_t parameter_count() const override { return 1; }
  Eigen::VectorXd initial_parameters(pois::Rng&) const override { return Eigen::VectorXd::Ones(1); }
  void act(const Eigen::Ref<const Eigen::MatrixXd>& params, const Eigen::Ref<const Eigen::MatrixXd>& obs,
           Eigen::Ref<Eigen::MatrixXd> actions) override {
    for (Eigen::Index k = 0; k < obs.cols(); ++k) actions(0, k) = gain_ * params(0, k) * obs(0, k);
  }

 private:
  double gain_;
  std::size_t obs_;
};

int live_count() {
  return live_gains;
}

// V(s, t) = the mean target of the last fit (0 before), so the loader tests can use a
// value function; throws from fit() on an empty batch.
class MeanValue final : public pois::ValueFunction {
 public:
  static pois::ParamSchema schema() {
    return pois::ParamSchema().real("offset", 0.0, "added to every prediction");
  }
  MeanValue(const pois::Params& p, const pois::Context&) : offset_(p.real("offset")) {}
  // One round: the sum of the targets.
  void begin_fit(Eigen::Index columns, pois::Rng&) override {
    if (columns == 0) throw std::invalid_argument("mean-value: nothing to fit");
    columns_ = columns;
    rounds_left_ = 1;
  }
  bool next_round(pois::FitRound& round) override {
    if (rounds_left_ == 0) return false;
    --rounds_left_;
    round.over_all_columns(1);
    return true;
  }
  void add_partial(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
                   const Eigen::Ref<const Eigen::VectorXd>& targets,
                   Eigen::Ref<Eigen::VectorXd> out) override {
    out(0) += targets.sum();
  }
  void finish_round(const Eigen::Ref<const Eigen::VectorXd>& sum) override {
    mean_ = sum(0) / static_cast<double>(columns_);
  }
  void predict(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
               Eigen::Ref<Eigen::VectorXd> values) override {
    values.setConstant(mean_ + offset_);
  }
  Eigen::VectorXd state() const override { return Eigen::VectorXd::Constant(1, mean_); }
  void restore(const Eigen::Ref<const Eigen::VectorXd>& state) override { mean_ = state(0); }

 private:
  double offset_, mean_ = 0.0;
  Eigen::Index columns_ = 0;
  int rounds_left_ = 0;
};

}  // namespace

POIS_ENVIRONMENT(walk, Walk, "1-D walk: x' = x + 0.1 a, reward -x^2")
POIS_ENVIRONMENT(throwing_task, ThrowingTask, "throws from step()")
POIS_CONTROLLER(refusing_controller, RefusingController, "throws from its factory")
POIS_CONTROLLER(gain_controller, GainController, "a = gain * theta * s, counts instances")
POIS_VALUE_FUNCTION(mean_value, MeanValue, "V = mean target of the last fit")
BOOST_DLL_ALIAS(live_count, testkit_live_count)
