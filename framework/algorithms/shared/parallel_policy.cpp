#include "algorithms/shared/parallel_policy.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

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

void ParallelPolicy::forward(const Eigen::VectorXd& theta, const Eigen::MatrixXd& observations,
                             Eigen::MatrixXd& distribution) {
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
