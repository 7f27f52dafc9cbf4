// Components with one planted defect each, for the tests of `pois check-plugin`: every
// component is correct except for the defect its name says, which one check must catch.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <pois/algorithm.hpp>
#include <pois/algorithms/packed_state.hpp>
#include <pois/pois.hpp>
#include <pois/settings.hpp>
#include <pois/worker_pool.hpp>

namespace pois::defects_plugin {

// A 1-D point mass, correct: obs (x, v) in [-10, 10]^2, action a force in [-1, 1].
class PointMass {
 public:
  static ParamSchema schema() { return ParamSchema().real("dt", 0.1, "time step (s)").range(1e-3, 1.0); }
  explicit PointMass(const Params& p) : dt_(p.real("dt")) {}
  Box observation_space() const { return Box::symmetric(2, 10.0); }
  Box action_space() const { return Box::symmetric(1, 1.0); }
  void reset(Rng& rng, double* obs) {
    x_ = rng.uniform(-1.0, 1.0);
    v_ = 0.0;
    write(obs);
  }
  Transition step(const double* a, Rng& rng, double* obs) {
    v_ = std::clamp(v_ + dt_ * std::clamp(a[0], -1.0, 1.0) + 0.01 * rng.normal(), -10.0, 10.0);
    x_ = std::clamp(x_ + dt_ * v_, -10.0, 10.0);
    write(obs);
    return {-x_ * x_, false};
  }

 protected:
  void write(double* obs) const {
    obs[0] = x_;
    obs[1] = v_;
  }
  double dt_, x_ = 0.0, v_ = 0.0;
};

// Non-determinism: a process-wide counter leaks into every reset.
class Nondeterministic : public PointMass {
 public:
  using PointMass::PointMass;
  static ParamSchema schema() { return PointMass::schema(); }
  void reset(Rng& rng, double* obs) {
    static int resets = 0;
    PointMass::reset(rng, obs);
    x_ += 1e-9 * ++resets;
    write(obs);
  }
};

// Allocation in step: keeps a history of observations, one new vector per step.
class AllocatingStep : public PointMass {
 public:
  using PointMass::PointMass;
  static ParamSchema schema() { return PointMass::schema(); }
  void reset(Rng& rng, double* obs) {
    history_.clear();
    PointMass::reset(rng, obs);
  }
  Transition step(const double* a, Rng& rng, double* obs) {
    const Transition t = PointMass::step(a, rng, obs);
    history_.emplace_back(obs, obs + 2);
    return t;
  }

 private:
  std::vector<std::vector<double>> history_;
};

// Non-finite output: the reward is a log barrier that is -inf at the action box's corners.
class NonFinite : public PointMass {
 public:
  using PointMass::PointMass;
  static ParamSchema schema() { return PointMass::schema(); }
  Transition step(const double* a, Rng& rng, double* obs) {
    Transition t = PointMass::step(a, rng, obs);
    t.reward += std::log(1.0 - std::abs(a[0]));
    return t;
  }
};

// Observation outside the space: declares |x| <= 0.5 but starts anywhere in [-1, 1].
class OutsideSpace : public PointMass {
 public:
  using PointMass::PointMass;
  static ParamSchema schema() { return PointMass::schema(); }
  Box observation_space() const { return Box::symmetric(2, 0.5); }
};

// Range not enforced: the range modifier follows the wrong (boolean) parameter, so the
// real it was meant for has none and the boolean's cannot be enforced.
class MisplacedRange : public PointMass {
 public:
  static ParamSchema schema() {
    return ParamSchema()
        .real("dt", 0.1, "time step (s), meant to be in [0.001, 1]")
        .boolean("noisy", true, "add noise")
        .range(1e-3, 1.0);
  }
  explicit MisplacedRange(const Params& p) : PointMass(p) {}
};

// Lane coupling: each lane's force also gets a little of the next lane's action.
class CoupledLanes final : public Environment {
 public:
  static ParamSchema schema() { return PointMass::schema(); }
  CoupledLanes(const Params& p, const Context& c) : tasks_(c.lanes ? c.lanes : 1, PointMass(p)) {}
  const Box& observation_space() const override { return observation_space_; }
  const Box& action_space() const override { return action_space_; }
  std::size_t lanes() const override { return tasks_.size(); }
  void reset(std::size_t lane, Rng& rng, double* obs) override { tasks_[lane].reset(rng, obs); }
  void step(const double* actions, const std::uint8_t* active, Rng* rngs, double* obs, double* rewards,
            std::uint8_t* terminals) override {
    const std::size_t n = tasks_.size();
    for (std::size_t k = 0; k < n; ++k) {
      if (!active[k]) continue;
      const std::size_t next = (k + 1) % n;
      const double leak = active[next] ? 0.01 * actions[next] : 0.0;
      const double a = actions[k] + leak;
      const Transition t = tasks_[k].step(&a, rngs[k], obs + 2 * k);
      rewards[k] = t.reward;
      terminals[k] = t.terminal;
    }
  }

 private:
  std::vector<PointMass> tasks_;
  Box observation_space_ = Box::symmetric(2, 10.0), action_space_ = Box::symmetric(1, 1.0);
};

// Wrong gradient: a linear-gaussian policy (mean W s + b, log std c) whose backward pass
// drops the factor of the bias term (half of it).
class WrongGradientPolicy final : public ActionPolicy {
 public:
  static ParamSchema schema() { return ParamSchema(); }
  WrongGradientPolicy(const Params&, const Context& c)
      : obs_(static_cast<Eigen::Index>(c.observation_space.dim())),
        act_(static_cast<Eigen::Index>(c.action_space.dim())) {}
  std::string_view family() const override { return diagonal_gaussian; }
  std::size_t parameter_count() const override { return static_cast<std::size_t>(act_ * obs_ + 2 * act_); }
  Eigen::VectorXd initial_parameters(Rng&) const override {
    return Eigen::VectorXd::Zero(static_cast<Eigen::Index>(parameter_count()));
  }
  void forward(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::MatrixXd>& s,
               Eigen::Ref<Eigen::MatrixXd> out) override {
    const Eigen::Map<const Eigen::MatrixXd> w(theta.data(), act_, obs_);
    out.topRows(act_) = (w * s).colwise() + theta.segment(act_ * obs_, act_);
    out.bottomRows(act_) = theta.tail(act_).replicate(1, s.cols());
  }
  void backward(const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::MatrixXd>& s,
                const Eigen::Ref<const Eigen::MatrixXd>& up, Eigen::Ref<Eigen::VectorXd> g) override {
    Eigen::Map<Eigen::MatrixXd>(g.data(), act_, obs_) += up.topRows(act_) * s.transpose();
    g.segment(act_ * obs_, act_) += 0.5 * up.topRows(act_).rowwise().sum();  // the defect: 0.5
    g.tail(act_) += up.bottomRows(act_).rowwise().sum();
  }

 private:
  Eigen::Index obs_, act_;
};

// Column coupling: a linear controller whose action also sees the batch's mean state.
class CoupledColumnsController final : public Controller {
 public:
  static ParamSchema schema() { return ParamSchema(); }
  CoupledColumnsController(const Params&, const Context& c)
      : obs_(static_cast<Eigen::Index>(c.observation_space.dim())),
        act_(static_cast<Eigen::Index>(c.action_space.dim())) {}
  std::size_t parameter_count() const override { return static_cast<std::size_t>(act_ * obs_); }
  Eigen::VectorXd initial_parameters(Rng&) const override {
    return Eigen::VectorXd::Zero(static_cast<Eigen::Index>(parameter_count()));
  }
  void act(const Eigen::Ref<const Eigen::MatrixXd>& params, const Eigen::Ref<const Eigen::MatrixXd>& s,
           Eigen::Ref<Eigen::MatrixXd> out) override {
    for (Eigen::Index k = 0; k < s.cols(); ++k)
      for (Eigen::Index i = 0; i < act_; ++i) {
        double a = 0.0;
        for (Eigen::Index j = 0; j < obs_; ++j) {
          const double mean = s.row(j).sum() / static_cast<double>(s.cols());  // the defect: the batch mean
          a += params(i + act_ * j, k) * (s(j, k) + 0.1 * mean);
        }
        out(i, k) = a;
      }
  }

 private:
  Eigen::Index obs_, act_;
};

// A step rule that decreases the surrogate: takes x0 + 0.01 n without looking at L there.
class BlindStep final : public StepRule {
 public:
  static ParamSchema schema() { return ParamSchema(); }
  BlindStep(const Params&, const Context&) {}
  StepResult step(Surrogate& f, const StepRequest& r) override {
    StepResult out;
    out.x = r.x0 + 0.01 * r.direction;
    SurrogatePoint p;
    f.evaluate(out.x, p, Derivatives::value_only);
    out.value = p.value;
    out.evaluations = 1;
    out.step_size = 0.01;
    return out;
  }
};

// A step rule that ignores its declared limit: always tries ten step sizes, keeps the best.
class UnlimitedStep final : public StepRule {
 public:
  static ParamSchema schema() {
    return ParamSchema().integer("max_iterations", 30, "surrogate evaluations per step at most").at_least(1);
  }
  UnlimitedStep(const Params&, const Context&) {}
  StepResult step(Surrogate& f, const StepRequest& r) override {
    StepResult out;
    out.x = r.x0;
    out.value = r.at_x0.value;
    SurrogatePoint p;
    for (int k = 0; k < 10; ++k) {  // the defect: max_iterations is never read
      const double alpha = std::ldexp(1.0, -k);
      const Eigen::VectorXd x = r.x0 + alpha * r.direction;
      ++out.evaluations;
      if (f.evaluate(x, p, Derivatives::value_only) && p.value > out.value) {
        out.x = x;
        out.value = p.value;
        out.step_size = alpha;
      }
    }
    return out;
  }
};

// An optimizer that ignores the host's iteration limit: 200 steps of gradient ascent.
class EndlessOptimizer final : public Optimizer {
 public:
  static ParamSchema schema() { return ParamSchema(); }
  EndlessOptimizer(const Params&, const Context&) {}
  PhaseResult optimize(Surrogate& f, const Eigen::VectorXd& x0, const PhaseLimits&) override {
    PhaseResult out;
    SurrogatePoint p;
    f.evaluate(x0, p, Derivatives::value_and_gradient);
    out.x = x0;
    out.value = p.value;
    out.evaluations = 1;
    Eigen::VectorXd x = x0;
    for (int k = 0; k < 200; ++k) {  // the defect: limits.max_iterations is never read
      x += 1e-4 * p.gradient;
      ++out.evaluations;
      ++out.iterations;
      if (!f.evaluate(x, p, Derivatives::value_and_gradient)) break;
      if (p.value > out.value) {
        out.x = x;
        out.value = p.value;
      }
    }
    out.status = "done";
    return out;
  }
};

// V = the mean target, fitted in one round whose partial is the block's mean instead of
// its sum (the defect: not additive over blocks, so a distributed fit would differ).
class BlockMeanValue final : public ValueFunction {
 public:
  static ParamSchema schema() { return ParamSchema(); }
  BlockMeanValue(const Params&, const Context&) {}
  void begin_fit(Eigen::Index, Rng&) override { rounds_left_ = 1; }
  bool next_round(FitRound& round) override {
    if (rounds_left_ == 0) return false;
    --rounds_left_;
    round.over_all_columns(1);
    return true;
  }
  void add_partial(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
                   const Eigen::Ref<const Eigen::VectorXd>& targets,
                   Eigen::Ref<Eigen::VectorXd> out) override {
    out(0) += targets.mean();
  }
  void finish_round(const Eigen::Ref<const Eigen::VectorXd>& sum) override { mean_ = sum(0); }
  void predict(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
               Eigen::Ref<Eigen::VectorXd> values) override {
    values.setConstant(mean_);
  }
  Eigen::VectorXd state() const override { return Eigen::VectorXd::Constant(1, mean_); }
  void restore(const Eigen::Ref<const Eigen::VectorXd>& s) override { mean_ = s(0); }

 private:
  double mean_ = 0.0;
  int rounds_left_ = 0;
};

// An action-based algorithm, correct with defect = "none": each update moves every
// parameter by 1e-3 mean(R) times the number of updates so far (its state), and throws an
// EpisodeError for an episode whose return is not finite. Each other `defect` plants one
// fault that one algorithm check must catch.
struct DefectSettings {
  std::string defect = "none";
};

class DefectiveAlgorithm final : public Algorithm {
 public:
  static const SettingsSchema<DefectSettings>& settings_schema() {
    static const SettingsSchema<DefectSettings> schema = [] {
      SettingsSchema<DefectSettings> s;
      s.string("defect", &DefectSettings::defect, "the fault planted");
      return s;
    }();
    return schema;
  }
  static AlgorithmSpec spec() {
    AlgorithmSpec a;
    a.settings = settings_schema().params();
    a.slots = {{"policy", {Kind::action_policy}, "", "", "the policy"}};
    a.columns = {{"mean_return", "the batch's mean return"}};
    return a;
  }
  DefectiveAlgorithm(const Params& p, const AlgorithmComponents& c)
      : defect_(settings_schema().read(p).defect), theta_(c.initial_parameters), pool_(c.pool) {
    static const std::vector<std::string> known = {"none",         "nondeterministic", "thread-dependent",
                                                   "forgetful",    "infinite-report",  "swallows-nan",
                                                   "wrong-episode"};
    if (std::find(known.begin(), known.end(), defect_) == known.end())
      throw ParamError("defect", "unknown defect \"" + defect_ + "\"");
  }
  Behaviour behaviour() const override { return Behaviour::action_based; }
  const Eigen::VectorXd& parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& x) override { theta_ = x; }
  IterationReport update(const Batch& batch) override {
    for (std::size_t i = 0; i < batch.episodes(); ++i)
      if (!std::isfinite(batch.returns(static_cast<Eigen::Index>(i))) && defect_ != "swallows-nan")
        throw EpisodeError(defect_ == "wrong-episode" ? 0 : i, "the return is not finite");
    ++updates_;
    double step = 1e-3 * batch.returns.mean() * static_cast<double>(updates_);
    static int calls = 0;  // process-wide: leaks from one instance into the next
    if (defect_ == "nondeterministic") step += 1e-9 * ++calls;
    if (defect_ == "thread-dependent") step += 1e-12 * static_cast<double>(pool_ ? pool_->size() : 1);
    theta_.array() += step;
    IterationReport r;
    r.columns = {batch.returns.mean()};
    if (defect_ == "infinite-report") r.bound = INFINITY;
    return r;
  }
  Eigen::VectorXd state() const override {
    if (defect_ == "forgetful") return {};
    return StateWriter().value(static_cast<double>(updates_)).done();
  }
  void restore(const Eigen::VectorXd& state) override {
    if (defect_ == "forgetful") return Algorithm::restore(state);
    StateReader r(state, "defective-algorithm");
    updates_ = static_cast<long>(r.value());
    r.finish();
  }

 private:
  std::string defect_;
  Eigen::VectorXd theta_;
  WorkerPool* pool_;
  long updates_ = 0;
};

}  // namespace pois::defects_plugin

POIS_ENVIRONMENT(nondeterministic, pois::defects_plugin::Nondeterministic, "defect: non-determinism")
POIS_ENVIRONMENT(coupled_lanes, pois::defects_plugin::CoupledLanes, "defect: lane coupling")
POIS_ENVIRONMENT(allocating_step, pois::defects_plugin::AllocatingStep, "defect: allocation in step")
POIS_ENVIRONMENT(non_finite, pois::defects_plugin::NonFinite, "defect: non-finite reward at the box corners")
POIS_ENVIRONMENT(outside_space, pois::defects_plugin::OutsideSpace, "defect: observation outside the space")
POIS_ENVIRONMENT(misplaced_range, pois::defects_plugin::MisplacedRange,
                 "defect: range on the wrong parameter")
POIS_ENVIRONMENT(point_mass, pois::defects_plugin::PointMass, "no defect: the base of the defective tasks")
POIS_ACTION_POLICY(wrong_gradient, pois::defects_plugin::WrongGradientPolicy, "defect: wrong gradient")
POIS_CONTROLLER(coupled_columns, pois::defects_plugin::CoupledColumnsController, "defect: column coupling")
POIS_STEP_RULE(blind_step, pois::defects_plugin::BlindStep, "defect: a step that lowers the surrogate")
POIS_STEP_RULE(unlimited_step, pois::defects_plugin::UnlimitedStep, "defect: ignores max_iterations")
POIS_VALUE_FUNCTION(block_mean, pois::defects_plugin::BlockMeanValue,
                    "defect: fit round not additive over blocks")
POIS_OPTIMIZER(endless, pois::defects_plugin::EndlessOptimizer, "defect: ignores the phase's max_iterations")
POIS_ALGORITHM(defective_algorithm, pois::defects_plugin::DefectiveAlgorithm,
               "an algorithm with the defect its setting names")
