#include "pois/algorithms/value_fit.hpp"

#include <stdexcept>
#include <string>

namespace pois {

namespace {

// Grow-only buffers of the fits on this thread: the round's description and its sum, and
// one block's members of a listed round, gathered contiguous for add_partial. After the
// first batch of a given size a fit allocates nothing here.
struct FitScratch {
  FitRound round;
  Eigen::VectorXd sum;
  Eigen::MatrixXd observations;
  Eigen::VectorXd time_steps, targets;
};

thread_local FitScratch scratch;

void reserve(Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() < cols) m.resize(rows, cols);
}

void reserve(Eigen::VectorXd& v, Eigen::Index size) {
  if (v.size() < size) v.resize(size);
}

// What the partial callbacks read; a single pointer so the std::function holds it without
// allocating.
struct FitInputs {
  ValueFunction* critic;
  const Batch* batch;
  const Eigen::VectorXd* time_steps;
  const Eigen::VectorXd* targets;
};

}  // namespace

void fit_value_function(ValueFunction& critic, BlockSums& sums, const Batch& batch,
                        const Eigen::VectorXd& time_steps, const Eigen::VectorXd& targets, Rng& rng) {
  const auto total = static_cast<Eigen::Index>(batch.timesteps());
  if (time_steps.size() != total || targets.size() != total)
    throw std::invalid_argument("value fit: " + std::to_string(time_steps.size()) + " time steps and " +
                                std::to_string(targets.size()) + " targets for a batch of " +
                                std::to_string(total) + " steps");
  const FitInputs in{&critic, &batch, &time_steps, &targets};
  const BlockSums::RangePartial range = [p = &in](Eigen::Index first, Eigen::Index count,
                                                  Eigen::Ref<Eigen::VectorXd> out) {
    p->critic->add_partial(p->batch->observations.middleCols(first, count),
                           p->time_steps->segment(first, count), p->targets->segment(first, count), out);
  };
  const BlockSums::ListPartial listed = [p = &in](std::span<const Eigen::Index> columns,
                                                  Eigen::Ref<Eigen::VectorXd> out) {
    const auto n = static_cast<Eigen::Index>(columns.size());
    FitScratch& s = scratch;
    reserve(s.observations, p->batch->observations.rows(), n);
    reserve(s.time_steps, n);
    reserve(s.targets, n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Index c = columns[static_cast<std::size_t>(k)];
      s.observations.col(k) = p->batch->observations.col(c);
      s.time_steps(k) = (*p->time_steps)(c);
      s.targets(k) = (*p->targets)(c);
    }
    p->critic->add_partial(s.observations.leftCols(n), s.time_steps.head(n), s.targets.head(n), out);
  };

  FitScratch& s = scratch;
  critic.begin_fit(total, rng);
  while (critic.next_round(s.round)) {
    const Eigen::Index n = s.round.sum_size;
    if (n < 0) throw std::logic_error("value fit: the critic described a round with a negative sum size");
    reserve(s.sum, n);
    auto sum = s.sum.head(n);
    sum.setZero();
    if (s.round.all_columns)
      sums.sum_all(n, range, sum);
    else
      sums.sum_over(s.round.columns, n, listed, sum);
    critic.finish_round(sum);
  }
}

void predict_values(ValueFunction& critic, const BlockSums& sums, const Batch& batch,
                    const Eigen::VectorXd& time_steps, Eigen::VectorXd& values) {
  const auto total = static_cast<Eigen::Index>(batch.timesteps());
  if (time_steps.size() != total)
    throw std::invalid_argument("value predictions: " + std::to_string(time_steps.size()) +
                                " time steps for a batch of " + std::to_string(total) + " steps");
  values.resize(total);
  for (std::size_t b = sums.first_block(); b < sums.last_block(); ++b) {
    const Eigen::Index first = sums.block_begin(b), count = sums.block_begin(b + 1) - first;
    if (count == 0) continue;
    critic.predict(batch.observations.middleCols(first, count), time_steps.segment(first, count),
                   values.segment(first, count));
  }
}

}  // namespace pois
