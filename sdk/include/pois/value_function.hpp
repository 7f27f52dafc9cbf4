// Value functions (critics): V(s, t) fitted to a batch of (state, time step, return-to-go),
// then evaluated. Baselines (REINFORCE with baseline = "value", TRPO, PPO) use them for
// advantages. Like policies, an instance may keep scratch buffers: the host never calls
// one instance from two threads at once. Its factory's Context has the observation space.
//
// A fit is a sequence of rounds, each a sum over columns of the batch that the host adds
// up. Why: in a distributed run (pois-mpi) each rank holds only the steps it sampled, and
// no batch of states crosses the network; only sums do. The host cuts the batch into
// fixed blocks of episodes, has the critic sum each block's columns (add_partial) and adds
// the blocks' partial sums in block order, so every rank gets the same total, bit for
// bit, for any number of ranks and threads. One process runs the very same rounds: a
// run's critic does not depend on how it is spread.
//
// What the host calls, once per batch:
//   begin_fit(T, rng)
//   while (next_round(round)) {
//     sum = 0 (round.sum_size entries)
//     for each block with columns in the round, in block order:
//       partial = 0; add_partial(that block's columns of the round, partial); sum += partial
//     finish_round(sum)
//   }
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "pois/component.hpp"
#include "pois/rng.hpp"

namespace pois {

// One round of a fit, as next_round() describes it: which columns the round sums over and
// how many numbers its sum has. The host keeps one FitRound across rounds and fits, so a
// critic that refills `columns` in place allocates nothing once it has grown.
struct FitRound {
  // Entries of the round's sum: add_partial's `out` and finish_round's `sum`.
  Eigen::Index sum_size = 0;
  // true: every column of the batch, 0 .. T-1. false: the columns listed in `columns`.
  bool all_columns = true;
  // When !all_columns: global column indices in [0, T), in the critic's order (a
  // minibatch drawn from the fit's rng, say); a column may be listed more than once.
  std::vector<Eigen::Index> columns;

  void over_all_columns(Eigen::Index size) {
    sum_size = size;
    all_columns = true;
    columns.clear();
  }
  // Then append the round's columns to `columns`.
  void over_listed_columns(Eigen::Index size) {
    sum_size = size;
    all_columns = false;
    columns.clear();
  }
};

class POIS_INTERFACE ValueFunction : public Component {
 public:
  // Starts a fit to a batch of `columns_total` (T >= 1) columns: their observations, time
  // steps within their episode (0, 1, ...) and targets reach the critic through
  // add_partial. Called once per batch. `rng` (derived by the host from the seed and the
  // iteration) is the only source of randomness allowed, so a run is reproducible; the
  // critic keeps it until the fit's last round (it lives as long as the fit). A fit may
  // start from the previous fit (warm start).
  virtual void begin_fit(Eigen::Index columns_total, Rng& rng) = 0;
  // Describes the next round in `round` and returns true, or returns false when the fit is
  // complete. Every rank's critic is in the same state here, so each describes the same
  // round (a listed round's columns drawn from the fit's rng are the same everywhere).
  virtual bool next_round(FitRound& round) = 0;
  // out (round.sum_size entries) += the round's summand over the given columns: one
  // block's members of the round, in the round's order (observations obs_dim x n,
  // time_steps and targets n, gathered by the host; n >= 1). The host calls it once per
  // block that has members, on the rank holding that block, and adds the partials in
  // block order, so the result must be additive over column subsets and depend on nothing
  // else: a sum over columns split into blocks equals the sum over them in one call, to
  // rounding. It must not change what later partials of the round compute.
  virtual void add_partial(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                           const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                           const Eigen::Ref<const Eigen::VectorXd>& targets,
                           Eigen::Ref<Eigen::VectorXd> out) = 0;
  // The round's total over its columns, the same bits on every rank: the critic takes its
  // step (a solve, an optimiser step, moments). A non-finite sum is an error it reports
  // by throwing, never a crash.
  virtual void finish_round(const Eigen::Ref<const Eigen::VectorXd>& sum) = 0;

  // values(t) = V(observations.col(t), time_steps(t)); each column from its own inputs only.
  // Before the first fit, the initial state's prediction (for example zero).
  virtual void predict(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                       const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                       Eigen::Ref<Eigen::VectorXd> values) = 0;
  // Everything a later fit or predict depends on, as a flat vector (checkpoints), and its
  // inverse: restore(state()) leaves predictions and future fits unchanged. Taken between
  // fits (a fit in progress is not part of the state).
  virtual Eigen::VectorXd state() const = 0;
  virtual void restore(const Eigen::Ref<const Eigen::VectorXd>& state) = 0;
};

}  // namespace pois
