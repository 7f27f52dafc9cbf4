// Collects a batch of episodes on a pool of workers. Episode i of iteration j draws
// everything from Rng::derive(seed, j, i, stream), and episodes are stored in index
// order, so the batch is bit-for-bit the same for any number of threads or lanes
// (given components that compute each lane's column independently, as the SDK asks).
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "distributed/communicator.hpp"
#include "pois/batch.hpp"
#include "pois/batch_layout.hpp"
#include "pois/environment.hpp"
#include "pois/worker_pool.hpp"
#include "sampling/actor.hpp"

namespace pois {

struct SamplerSettings {
  std::uint64_t seed = 1;
  std::size_t episodes = 100;
  std::size_t horizon = 500;
  double gamma = 1.0;
  std::size_t lanes = 16;
  bool record_steps = true;  // observations, actions, rewards per step (action-based methods)
  bool antithetic = false;   // parameter-based: episode 2k+1 mirrors episode 2k's parameters
};

class Sampler {
 public:
  using EnvironmentFactory = std::function<std::shared_ptr<Environment>(std::size_t lanes)>;
  using ActorFactory = std::function<std::unique_ptr<Actor>(std::size_t lanes)>;

  // Makes one environment (with `lanes` copies) and one actor per worker of `pool` up
  // front (no more workers than episodes). The pool must outlive the sampler.
  Sampler(const SamplerSettings& settings, const EnvironmentFactory& make_environment,
          const ActorFactory& make_actor, WorkerPool& pool);
  ~Sampler();
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;

  // Fills `batch` with the episodes of `iteration` at behavioural parameters `x`.
  // An exception in any worker is rethrown here after all workers have stopped.
  // With a communicator of K ranks, this rank samples its episodes of batch_layout() only
  // and the ranks exchange their episodes, so every rank holds the whole batch (or its
  // per-episode numbers and its own steps: set_communicator), the same bytes as one
  // process collects; a rank's failure throws RankFailure on every rank.
  void collect(std::uint64_t iteration, const Eigen::VectorXd& x, Batch& batch);

  // Null (the default): one process. The communicator must outlive the sampler.
  // `exchange_steps` false: the ranks exchange only the per-episode numbers, and each
  // keeps its own episodes' steps (Batch::local_first, local_last).
  void set_communicator(Communicator* communicator, bool exchange_steps = true) {
    communicator_ = communicator;
    exchange_steps_ = exchange_steps;
  }
  // Seconds all collect() calls spent exchanging episodes (and waiting for other ranks).
  double exchange_seconds() const { return exchange_s_; }
  // Bytes this rank sent in the last exchange.
  std::size_t exchange_bytes() const { return exchange_bytes_; }

  const SamplerSettings& settings() const { return settings_; }

 private:
  struct Lane;
  struct Worker;
  void work(Worker& w);
  void exchange(std::size_t first, std::size_t last);

  SamplerSettings settings_;
  WorkerPool& pool_;
  std::size_t observation_dim_ = 0, action_dim_ = 0, parameter_dim_ = 0;
  std::vector<std::unique_ptr<Worker>> workers_;

  // Per-episode slots of capacity `horizon`, written by whichever thread runs the episode.
  Eigen::MatrixXd slot_observations_, slot_actions_, slot_parameters_;
  Eigen::VectorXd slot_rewards_, slot_returns_, slot_undiscounted_;
  std::vector<std::size_t> slot_lengths_;
  std::vector<std::uint8_t> slot_terminated_;

  // The job of the current collect() call.
  std::uint64_t iteration_ = 0;
  std::atomic<std::size_t> next_episode_{0};
  std::size_t last_episode_ = 0;  // this rank's episodes end here

  Communicator* communicator_ = nullptr;
  bool exchange_steps_ = true;
  std::vector<double> send_, receive_;
  std::vector<std::size_t> counts_;
  double exchange_s_ = 0;
  std::size_t exchange_bytes_ = 0;
};

}  // namespace pois
