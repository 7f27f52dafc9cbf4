// The algorithm kind: what the run loop asks of an algorithm, what an iteration reports,
// and what an algorithm declares about itself (how it samples, its settings, the
// components it needs, its own progress columns). Register one with POIS_ALGORITHM
// (pois/plugin.hpp); the building blocks of the built-in ones (estimators, bounds, the
// offline loop, natural gradients, block sums) are the toolkit pois::algorithms
// (pois/algorithms/).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pois/batch.hpp"
#include "pois/component.hpp"
#include "pois/distribution.hpp"
#include "pois/divergence.hpp"
#include "pois/optimization.hpp"
#include "pois/params.hpp"
#include "pois/policy.hpp"
#include "pois/value_function.hpp"

namespace pois {

class Communicator;  // pois/communicator.hpp
class WorkerPool;    // pois/worker_pool.hpp

// Numbers an iteration reports (progress.csv columns); NaN where not applicable.
struct IterationReport {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double bound = nan;          // surrogate at the accepted point
  double bound_start = nan;    // surrogate at the behavioural point (= estimate there)
  double estimate = nan;       // J at the accepted point
  double divergence = nan;     // d_2 (or its estimate) accepted vs behavioural
  double ess = nan;            // effective sample size of the accepted point's weights
  double gradient_norm = nan;  // sqrt(g^T G^-1 g) at the behavioural point
  double step_size = nan;      // sum of accepted step sizes of the offline phase
  int offline_iterations = 0;
  int evaluations = 0;  // surrogate evaluations (line-search steps included)
  int rollbacks = 0;    // NaN/inf evaluations rolled back
  // The algorithm's own columns (AlgorithmSpec::columns), in declared order; NaN (or a
  // shorter vector) leaves a cell empty.
  std::vector<double> columns;
  // Per episode, the log importance weight of the accepted target against the behavioural
  // distribution (POIS methods; A-POIS: the sum over the episode's steps of the log ratio
  // of action densities). Empty where the algorithm has none (baselines, no update).
  Eigen::VectorXd log_weights;
  std::vector<std::string> events;  // warnings worth a line in the run log
};

// Whether the sampler acts with an action policy at `parameters`, or samples
// per-episode controller parameters from a hyperpolicy at `parameters`.
enum class Behaviour { action_based, parameter_based };

class POIS_INTERFACE Algorithm {
 public:
  virtual ~Algorithm() = default;
  Algorithm() = default;
  Algorithm(const Algorithm&) = delete;
  Algorithm& operator=(const Algorithm&) = delete;

  virtual Behaviour behaviour() const = 0;
  // Behavioural parameters for the next batch: theta (action-based) or rho (parameter-based).
  virtual const Eigen::VectorXd& parameters() const = 0;
  virtual void set_parameters(const Eigen::VectorXd& x) = 0;
  // Offline phase on the batch collected at parameters(); moves parameters() on.
  virtual IterationReport update(const Batch& batch) = 0;
  // Parameter-based methods with symmetric sampling: episodes 2k and 2k+1 use theta and
  // its mirror image about the hyperpolicy's mean (the sampler draws them so).
  virtual bool antithetic_sampling() const { return false; }
  // What the next update() depends on besides parameters() (optimiser moments, the
  // critic's fit, counters, past batches), as a flat vector for checkpoints; empty when
  // nothing. restore(state()) makes later updates identical; a vector of the wrong size
  // throws std::invalid_argument.
  virtual Eigen::VectorXd state() const { return {}; }
  virtual void restore(const Eigen::VectorXd& state) {
    if (state.size() != 0)
      throw std::invalid_argument("the algorithm keeps no state, the checkpoint has " +
                                  std::to_string(state.size()) + " values");
  }
  // A distributed run (pois/communicator.hpp) hands the ranks' communicator to the
  // algorithm before the first batch. True: update() works from this rank's episodes'
  // steps (Batch::local_first, local_last), exchanging only sums in the fixed order of
  // pois/batch_layout.hpp, so no step crosses the network; false (the default): every
  // rank receives the whole batch and runs the same update.
  virtual bool distribute(Communicator* /*communicator*/) { return false; }
};

// The components an algorithm works with (non-owning; the run keeps them alive).
struct AlgorithmComponents {
  ActionPolicy* policy = nullptr;                // action-based
  ParameterDistribution* hyperpolicy = nullptr;  // parameter-based
  Divergence* divergence = nullptr;
  StepRule* step_rule = nullptr;  // at most one of step_rule, optimizer
  Optimizer* optimizer = nullptr;
  Eigen::VectorXd initial_parameters;  // theta0 (action-based) or rho0 (parameter-based)
  // Parameter-based: the controller the hyperpolicy is over (grouped methods read its
  // parameter groups), and a factory of new instances of the manifest's hyperpolicy over
  // `parameter_dim` parameters (one per group of N-POIS). Either may be empty where unused.
  Controller* controller = nullptr;
  std::function<std::shared_ptr<ParameterDistribution>(std::size_t parameter_dim)> make_hyperpolicy;
  // Batched work: the run's workers (null: the calling thread only) and, action-based, a
  // factory of further instances of `policy` for them. Either may be empty.
  WorkerPool* pool = nullptr;
  std::function<std::shared_ptr<ActionPolicy>()> make_policy;
  // Baselines: the critic (null where the algorithm has no [value_function] slot), the
  // run's discount and seed (the algorithm's own random draws derive from it).
  ValueFunction* value_function = nullptr;
  double gamma = 1.0;
  std::uint64_t seed = 1;
  // Episodes per batch (run.episodes): symmetric PGPE needs them in pairs.
  std::size_t episodes = 0;
};

// A slot of the manifest an algorithm fills with a component.
struct SlotInfo {
  std::string name;            // manifest table: "policy", "hyperpolicy", ...
  std::vector<Kind> kinds;     // kinds accepted in the slot
  std::string default_plugin;  // empty: the manifest must name the component
  std::string default_component;
  std::string description;
  // A distribution family the component must belong to (the host evaluates its
  // densities), or empty for any. Divergences must always match the family of the
  // algorithm's behavioural distribution (policy or hyperpolicy).
  std::string family = {};
  // The algorithm may run without it (the host fills the slot anyway): P-POIS's and
  // PGPE's controller serves the sampler only, reinforce's critic baseline = "value" only.
  bool optional = false;
};

// A progress.csv column of the algorithm's own, after the columns every run has: TRPO's
// KL of the accepted step, PPO's clip fraction. The console line and `pois plot` show it
// too. Names are lowercase letters, digits and '_', distinct from the common columns.
struct ReportColumn {
  std::string name;
  std::string description;
  bool count = false;  // written as an integer
};

// What an algorithm declares about itself (its record's spec()).
struct AlgorithmSpec {
  Behaviour behaviour = Behaviour::action_based;
  ParamSchema settings;         // the [algorithm] table's keys besides name and plugin
  std::vector<SlotInfo> slots;  // besides [environment], which every algorithm has
  std::vector<ReportColumn> columns;
};

// A component that does not fit the slot its algorithm declares for it: `slot` names the
// manifest table.
struct SlotMismatch : std::invalid_argument {
  SlotMismatch(std::string slot_name, const std::string& message)
      : std::invalid_argument(message), slot(std::move(slot_name)) {}
  std::string slot;
};

// An update that failed because of one episode of the batch (a non-finite value it
// produced, say): the host reports the episode with the iteration.
struct EpisodeError : std::runtime_error {
  EpisodeError(std::size_t failed_episode, const std::string& message)
      : std::runtime_error(message), episode(failed_episode) {}
  std::size_t episode;
};

}  // namespace pois
