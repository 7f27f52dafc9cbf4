#include "pois/algorithms/parallel_policy.hpp"

#include <algorithm>

#include <stdexcept>
#include <utility>
#include "pois/batch_layout.hpp"

namespace pois {

ParallelPolicy::ParallelPolicy(ActionPolicy& primary, Factory make_instance, WorkerPool* pool,
                               Eigen::Index chunk_columns)
    : primary_(primary),
      make_instance_(std::move(make_instance)),
      pool_(pool),
      chunk_columns_(chunk_columns) {
  if (chunk_columns_ <= 0) throw std::invalid_argument("parallel policy: chunks need at least one column");
}

std::size_t ParallelPolicy::chunks(Eigen::Index columns) const {
  return static_cast<std::size_t>((columns + chunk_columns_ - 1) / chunk_columns_);
}

void ParallelPolicy::ensure_instances(std::size_t count) {
  if (!make_instance_) return;
  while (instances_.size() + 1 < count) {
    auto p = make_instance_();
    if (!p || p->parameter_count() != primary_.parameter_count())
      throw std::runtime_error("parallel policy: the factory made an instance unlike the primary policy");
    instances_.push_back(std::move(p));
  }
}

void ParallelPolicy::reserve(Eigen::Index columns) {
  const std::size_t workers = pool_ ? pool_->size() : 1;
  ensure_instances(std::max(chunks(columns), workers));
}

void ParallelPolicy::set_layout(const Batch& batch, Communicator* communicator) {
  const std::size_t n = batch.episodes();
  const BatchLayout l =
      communicator ? batch_layout(n, communicator->rank(), communicator->size()) : batch_layout(n, 0, 1);
  layout_ = true;
  communicator_ = communicator;
  layout_chunks_.clear();
  local_blocks_ = l.last_block - l.first_block;
  for (std::size_t b = l.first_block; b < l.last_block; ++b) {
    const auto lo = static_cast<Eigen::Index>(batch.offsets[block_start(n, b)]);
    const auto hi = static_cast<Eigen::Index>(batch.offsets[block_start(n, b + 1)]);
    for (Eigen::Index c = lo; c < hi; c += chunk_columns_)
      layout_chunks_.push_back({c, std::min(chunk_columns_, hi - c), b - l.first_block});
  }
  ensure_instances(std::max(layout_chunks_.size(), pool_ ? pool_->size() : std::size_t{1}));
}

void ParallelPolicy::forward(const Eigen::VectorXd& theta, const Eigen::MatrixXd& observations,
                             Eigen::MatrixXd& distribution) {
  if (layout_) {
    const auto chunk = [&](std::size_t c, std::size_t /*worker*/) {
      const Chunk& k = layout_chunks_[c];
      instance(c).forward(theta, observations.middleCols(k.first, k.columns),
                          distribution.middleCols(k.first, k.columns));
    };
    if (parallel())
      pool_->for_each(layout_chunks_.size(), chunk);
    else
      for (std::size_t c = 0; c < layout_chunks_.size(); ++c) chunk(c, 0);
    return;
  }
  const Eigen::Index t = observations.cols();
  const std::size_t n = chunks(t);
  ensure_instances(n);
  // Forward is column-wise (the SDK asks it), so chunks give the same numbers as one call.
  const auto chunk = [&](std::size_t c, std::size_t /*worker*/) {
    const Eigen::Index lo = static_cast<Eigen::Index>(c) * chunk_columns_;
    const Eigen::Index len = std::min(chunk_columns_, t - lo);
    instance(c).forward(theta, observations.middleCols(lo, len), distribution.middleCols(lo, len));
  };
  if (parallel())
    pool_->for_each(n, chunk);
  else
    for (std::size_t c = 0; c < n; ++c) chunk(c, 0);
}

void ParallelPolicy::backward(const Eigen::VectorXd& theta, const Eigen::MatrixXd& observations,
                              const Eigen::MatrixXd& upstream, Eigen::VectorXd& gradient) {
  if (layout_) {
    const Eigen::Index p = gradient.size();
    const std::size_t n = layout_chunks_.size();
    chunk_gradients_.resize(p, static_cast<Eigen::Index>(n));
    const auto chunk = [&](std::size_t c, std::size_t /*worker*/) {
      const Chunk& k = layout_chunks_[c];
      auto g = chunk_gradients_.col(static_cast<Eigen::Index>(c));
      g.setZero();
      instance(c).backward(theta, observations.middleCols(k.first, k.columns),
                           upstream.middleCols(k.first, k.columns), g);
    };
    if (parallel())
      pool_->for_each(n, chunk);
    else
      for (std::size_t c = 0; c < n; ++c) chunk(c, 0);
    // Each block's chunks in order, then the blocks in order, over the ranks.
    block_gradients_.setZero(p, static_cast<Eigen::Index>(local_blocks_));
    for (std::size_t c = 0; c < n; ++c)
      block_gradients_.col(static_cast<Eigen::Index>(layout_chunks_[c].block)) +=
          chunk_gradients_.col(static_cast<Eigen::Index>(c));
    if (communicator_)
      communicator_->ordered_sum(block_gradients_.data(), static_cast<std::size_t>(p), local_blocks_,
                                 gradient.data());
    else
      for (std::size_t b = 0; b < local_blocks_; ++b)
        gradient += block_gradients_.col(static_cast<Eigen::Index>(b));
    return;
  }
  const Eigen::Index t = observations.cols(), p = gradient.size();
  const std::size_t n = chunks(t);
  if (n == 0) return;
  ensure_instances(n);
  chunk_gradients_.resize(p, static_cast<Eigen::Index>(n));  // keeps its allocation for a same-size batch
  const auto chunk = [&](std::size_t c, std::size_t /*worker*/) {
    const Eigen::Index lo = static_cast<Eigen::Index>(c) * chunk_columns_;
    const Eigen::Index len = std::min(chunk_columns_, t - lo);
    auto g = chunk_gradients_.col(static_cast<Eigen::Index>(c));
    g.setZero();
    instance(c).backward(theta, observations.middleCols(lo, len), upstream.middleCols(lo, len), g);
  };
  if (parallel())
    pool_->for_each(n, chunk);
  else
    for (std::size_t c = 0; c < n; ++c) chunk(c, 0);
  for (std::size_t c = 0; c < n; ++c) gradient += chunk_gradients_.col(static_cast<Eigen::Index>(c));
}

void ParallelPolicy::backward_segments(const Eigen::VectorXd& theta, const Eigen::MatrixXd& observations,
                                       const Eigen::MatrixXd& upstream,
                                       const std::vector<std::size_t>& offsets, Eigen::MatrixXd& scores) {
  if (offsets.empty()) return;
  const std::size_t n = offsets.size() - 1;
  const std::size_t workers = parallel() ? pool_->size() : 1;
  ensure_instances(workers);
  // Which worker takes which segment depends on timing, and an instance's scratch grows
  // to the widest call it has seen. So the longest segment goes through every worker's
  // instance once first: later calls then allocate nothing, whoever takes what.
  std::size_t longest = 0, at = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (offsets[i + 1] - offsets[i] <= longest) continue;
    longest = offsets[i + 1] - offsets[i];
    at = i;
  }
  if (workers > 1 && longest > segment_capacity_) {
    const auto lo = static_cast<Eigen::Index>(offsets[at]);
    const auto len = static_cast<Eigen::Index>(longest);
    segment_scratch_.resize(scores.rows());
    for (std::size_t w = 0; w < workers; ++w) {
      segment_scratch_.setZero();
      instance(w).backward(theta, observations.middleCols(lo, len), upstream.middleCols(lo, len),
                           segment_scratch_);
    }
    segment_capacity_ = longest;
  }
  // One instance per worker: segments are independent, each written to its own column.
  const auto segment = [&](std::size_t i, std::size_t worker) {
    const auto lo = static_cast<Eigen::Index>(offsets[i]);
    const auto len = static_cast<Eigen::Index>(offsets[i + 1]) - lo;
    if (len == 0) return;
    instance(worker).backward(theta, observations.middleCols(lo, len), upstream.middleCols(lo, len),
                              scores.col(static_cast<Eigen::Index>(i)));
  };
  if (parallel())
    pool_->for_each(n, segment);
  else
    for (std::size_t i = 0; i < n; ++i) segment(i, 0);
}

}  // namespace pois
