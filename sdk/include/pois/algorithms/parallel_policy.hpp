// An action policy's batched forward and backward passes over the T states of a batch,
// split into chunks of a fixed number of columns that the pool's workers evaluate in
// parallel. Each chunk has its own policy instance, so a backward() right after a
// forward() at the same point finds that chunk's activations still cached. Chunk
// boundaries do not depend on the number of workers and chunk gradients are added in
// chunk order, so every result is the same for any number of threads.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "pois/batch.hpp"
#include "pois/communicator.hpp"
#include "pois/component.hpp"  // POIS_API
#include "pois/policy.hpp"
#include "pois/worker_pool.hpp"

namespace pois {

class POIS_API ParallelPolicy {
 public:
  using Factory = std::function<std::shared_ptr<ActionPolicy>()>;
  static constexpr Eigen::Index default_chunk_columns = 2048;

  // `primary` serves chunk 0; `make_instance` makes the instances of further chunks
  // (without it, `primary` serves every chunk and the pool is not used). The pool may
  // be null (one worker).
  ParallelPolicy(ActionPolicy& primary, Factory make_instance = {}, WorkerPool* pool = nullptr,
                 Eigen::Index chunk_columns = default_chunk_columns);

  const ActionPolicy& primary() const { return primary_; }
  // Makes the instances a batch of T states needs; call before forward/backward so that
  // those never allocate instances themselves.
  void reserve(Eigen::Index columns);

  // From now on the passes are over `batch` (its observations, or matrices of the same
  // columns) as distributed/batch_layout.hpp splits it: forward and backward cover the
  // columns of this rank's blocks only (every block with no communicator), chunked within
  // each block, and backward sums each block's chunks in order, then the blocks in block
  // order over all ranks (Communicator::ordered_sum). The result is the same for any
  // number of ranks and threads. Without a layout, chunks run over all columns.
  void set_layout(const Batch& batch, Communicator* communicator);

  // distribution = pi_theta at every column of `observations`.
  void forward(const Eigen::VectorXd& theta, const Eigen::MatrixXd& observations,
               Eigen::MatrixXd& distribution);
  // gradient += sum_t (d distribution_t / d theta)^T upstream_t.
  void backward(const Eigen::VectorXd& theta, const Eigen::MatrixXd& observations,
                const Eigen::MatrixXd& upstream, Eigen::VectorXd& gradient);
  // scores.col(i) += the backward pass over columns [offsets[i], offsets[i+1]) alone,
  // for every segment i (the per-episode score vectors of the natural gradient).
  void backward_segments(const Eigen::VectorXd& theta, const Eigen::MatrixXd& observations,
                         const Eigen::MatrixXd& upstream, const std::vector<std::size_t>& offsets,
                         Eigen::MatrixXd& scores);

 private:
  std::size_t chunks(Eigen::Index columns) const;
  bool parallel() const { return pool_ != nullptr && pool_->size() > 1 && static_cast<bool>(make_instance_); }
  ActionPolicy& instance(std::size_t i) { return i == 0 || !make_instance_ ? primary_ : *instances_[i - 1]; }
  void ensure_instances(std::size_t count);

  ActionPolicy& primary_;
  Factory make_instance_;
  WorkerPool* pool_;
  Eigen::Index chunk_columns_;
  std::vector<std::shared_ptr<ActionPolicy>> instances_;  // chunks 1, 2, ...
  Eigen::MatrixXd chunk_gradients_;                       // P x chunks
  std::size_t segment_capacity_ = 0;  // every worker's instance has seen a segment this long
  Eigen::VectorXd segment_scratch_;   // the gradient of those sizing passes, discarded

  // With a layout: this rank's chunks (first column, columns, local block), the block
  // partial sums (P x local blocks) and the ranks' communicator (null: one process).
  struct Chunk {
    Eigen::Index first, columns;
    std::size_t block;
  };
  bool layout_ = false;
  std::vector<Chunk> layout_chunks_;
  std::size_t local_blocks_ = 0;
  Communicator* communicator_ = nullptr;
  Eigen::MatrixXd block_gradients_;
};

}  // namespace pois
