// A run's parts built from a resolved manifest: the components (each guarded and owning
// its library), the algorithm and the sampler. Building does everything but sampling,
// so `pois validate` builds one to refuse what factories refuse.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "manifest/resolve.hpp"
#include "pois/algorithm.hpp"
#include "pois/environment.hpp"
#include "pois/worker_pool.hpp"
#include "sampling/sampler.hpp"

namespace pois {

class Experiment {
 public:
  // Throws InputError (a factory refused its parameters, families do not match, the
  // algorithm refused its settings) naming the manifest table concerned.
  explicit Experiment(const ResolvedManifest& manifest);
  ~Experiment();

  const ResolvedManifest& manifest() const { return manifest_; }
  // Recorded in the run directory's manifest copy.
  void set_output_directory(const std::string& directory) { manifest_.run.output = directory; }
  Algorithm& algorithm() { return *algorithm_; }
  const Algorithm& algorithm() const { return *algorithm_; }
  Sampler& sampler() { return *sampler_; }
  // What the algorithm was made with (`pois check-plugin` makes more instances over them).
  const AlgorithmComponents& components() const { return parts_; }
  // The ranks of a distributed run (null: one process); must outlive the experiment.
  void set_communicator(Communicator* communicator) {
    const bool keeps_steps = algorithm_->distribute(communicator);
    collective_update_ = keeps_steps && communicator && communicator->size() > 1;
    sampler_->set_communicator(communicator, !keeps_steps);
  }
  // The algorithm's update exchanges sums with the other ranks as it goes (its steps stay
  // on their ranks), so a rank that fails inside it cannot wait for an agreement.
  bool collective_update() const { return collective_update_; }
  Batch& batch() { return batch_; }
  std::size_t threads() const { return pool_->size(); }
  // Single-lane instances for evaluation (`pois eval`); the sampler has its own.
  Environment& environment() { return *probe_environment_; }
  ActionPolicy* action_policy();         // action-based runs, else nullptr
  Controller* controller();              // parameter-based runs, else nullptr
  ParameterDistribution* hyperpolicy();  // parameter-based runs, else nullptr
  // "a-pois on analytic/cartpole-classic with gaussian/linear-policy"
  std::string description() const;

  // progress.csv's columns after the common ones: sigma_min, sigma_median and sigma_max of
  // the behavioural distribution when it is of the diagonal-gaussian family, then the
  // algorithm's own.
  const std::vector<ReportColumn>& progress_columns() const { return progress_columns_; }
  // The behavioural distribution's deviations at `parameters` (the batch's): a
  // hyperpolicy's per parameter; an action policy's per action dimension at the first
  // state of `batch`'s episode 0 (which rank 0 holds). Empty without those columns.
  std::vector<double> deviations(const Eigen::VectorXd& parameters, const Batch& batch);

 private:
  std::shared_ptr<Component> create(const ComponentChoice& choice, const Context& context) const;

  ResolvedManifest manifest_;
  bool collective_update_ = false;
  std::unique_ptr<WorkerPool> pool_;  // the run's threads: sampling and batched offline work
  std::shared_ptr<Environment> probe_environment_;
  std::vector<std::shared_ptr<Component>> components_;  // one per slot of the algorithm
  AlgorithmComponents parts_;                           // non-owning views of components_
  std::shared_ptr<Algorithm> algorithm_;                // guarded; holds its library
  std::unique_ptr<Sampler> sampler_;
  Batch batch_;
  std::vector<ReportColumn> progress_columns_;
  bool reports_deviations_ = false;
  std::shared_ptr<ActionPolicy> deviation_policy_;  // its own instance: the algorithm's keep their caches
  Eigen::MatrixXd deviation_state_, deviation_distribution_;
};

}  // namespace pois
