// A critic's fit and predictions over a batch whose steps may be spread over ranks: the
// critic's fit rounds (pois/value_function.hpp) are summed block by block (BlockSums),
// and predictions are made block by block, so a run's critic is the same for any number
// of ranks and threads and no step crosses the network.
#pragma once

#include <Eigen/Core>

#include "pois/algorithms/block_sums.hpp"
#include "pois/batch.hpp"
#include "pois/component.hpp"  // POIS_API
#include "pois/rng.hpp"
#include "pois/value_function.hpp"

namespace pois {

// Fits `critic` to (observations, time_steps, targets) at this rank's columns of `batch`
// (`sums` set to the batch's layout). time_steps and targets are indexed by the batch's
// columns; entries outside this rank's columns are not read.
POIS_API void fit_value_function(ValueFunction& critic, BlockSums& sums, const Batch& batch,
                                 const Eigen::VectorXd& time_steps, const Eigen::VectorXd& targets, Rng& rng);

// values(c) = V(observation c, time_steps(c)) at this rank's columns, one predict() call
// per block; values is resized to the batch's columns, the other entries left unset.
POIS_API void predict_values(ValueFunction& critic, const BlockSums& sums, const Batch& batch,
                             const Eigen::VectorXd& time_steps, Eigen::VectorXd& values);

}  // namespace pois
