// Test algorithms (pois-algokit.so, in the test plugin directory only): one that shadows
// the built-in p-pois, one whose constructor throws, one whose update throws an
// EpisodeError, and one that declares a column progress.csv already has.
#include <pois/plugin.hpp>
#include <stdexcept>

namespace {

std::vector<pois::SlotInfo> p_pois_slots() {
  return {
      {"policy", {pois::Kind::controller}, "", "", "controller", "", true},
      {"hyperpolicy", {pois::Kind::parameter_distribution}, "gaussian", "diagonal-gaussian", "hyperpolicy"},
      {"divergence", {pois::Kind::divergence}, "gaussian", "renyi", "divergence"},
      {"step", {pois::Kind::step_rule, pois::Kind::optimizer}, "linesearch", "parabolic", "step"},
  };
}

// Keeps its parameters: enough to be resolved, built and run.
class Still : public pois::Algorithm {
 public:
  Still(const pois::Params&, const pois::AlgorithmComponents& c) : parameters_(c.initial_parameters) {}
  pois::Behaviour behaviour() const override { return pois::Behaviour::parameter_based; }
  const Eigen::VectorXd& parameters() const override { return parameters_; }
  void set_parameters(const Eigen::VectorXd& x) override { parameters_ = x; }
  pois::IterationReport update(const pois::Batch&) override { return {}; }

 private:
  Eigen::VectorXd parameters_;
};

struct ShadowPPois : Still {
  using Still::Still;
  static pois::AlgorithmSpec spec() {
    pois::AlgorithmSpec s;
    s.behaviour = pois::Behaviour::parameter_based;
    s.settings.real("delta", 0.4, "unused");
    s.slots = p_pois_slots();
    return s;
  }
};

struct ThrowingStart : Still {
  ThrowingStart(const pois::Params& p, const pois::AlgorithmComponents& c) : Still(p, c) {
    throw std::runtime_error("refuses to start");
  }
  static pois::AlgorithmSpec spec() { return ShadowPPois::spec(); }
};

struct ThrowingUpdate : Still {
  using Still::Still;
  pois::IterationReport update(const pois::Batch&) override {
    throw pois::EpisodeError(3, "its return is not usable");
  }
  static pois::AlgorithmSpec spec() { return ShadowPPois::spec(); }
};

struct RepeatedColumn : Still {
  using Still::Still;
  static pois::AlgorithmSpec spec() {
    pois::AlgorithmSpec s = ShadowPPois::spec();
    s.columns = {{"bound", "the common column again"}};
    return s;
  }
};

}  // namespace

POIS_ALGORITHM(p_pois, ShadowPPois, "A p-pois that keeps its parameters (shadows the built-in one)")
POIS_ALGORITHM(throwing_start, ThrowingStart, "Throws in its constructor")
POIS_ALGORITHM(throwing_update, ThrowingUpdate, "Throws an EpisodeError in update()")
POIS_ALGORITHM(repeated_column, RepeatedColumn, "Declares a progress.csv column that exists")
