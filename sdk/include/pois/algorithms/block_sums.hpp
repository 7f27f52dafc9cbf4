// Sums over a batch's steps that come out the same for any number of ranks and threads.
// A block's partial sum is computed from that block's columns alone, and the partials are
// added in block order (distributed/batch_layout.hpp, Communicator::ordered_sum), so only
// sums cross the network and each rank reads only the columns it sampled. One process
// runs the same arithmetic: a run's results do not depend on how many ranks it has.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "pois/batch.hpp"
#include "pois/communicator.hpp"
#include "pois/component.hpp"  // POIS_API

namespace pois {

class POIS_API BlockSums {
 public:
  // out (length n, zero on entry) += the summand over columns [first, first + count),
  // which lie in one block.
  using RangePartial =
      std::function<void(Eigen::Index first, Eigen::Index count, Eigen::Ref<Eigen::VectorXd> out)>;
  // out (length n, zero on entry) += the summand over `columns` (global column indices, in
  // the order the caller listed them), which lie in one block.
  using ListPartial =
      std::function<void(std::span<const Eigen::Index> columns, Eigen::Ref<Eigen::VectorXd> out)>;

  // The batch's blocks and this rank's share of them (communicator null: one process,
  // every block). Call again whenever the batch changes.
  void set_layout(const Batch& batch, Communicator* communicator);

  std::size_t blocks() const { return block_columns_.empty() ? 0 : block_columns_.size() - 1; }
  // This rank's blocks [first_block(), last_block()); block b is columns
  // [block_begin(b), block_begin(b + 1)). Work per block (a critic's predictions, say)
  // makes the same calls for any number of ranks.
  std::size_t first_block() const { return first_block_; }
  std::size_t last_block() const { return last_block_; }
  Eigen::Index block_begin(std::size_t block) const { return block_columns_[block]; }
  // The block holding column c of the batch.
  std::size_t block_of(Eigen::Index column) const;
  // This rank's columns: [first_column(), end_column()).
  Eigen::Index first_column() const { return block_columns_.empty() ? 0 : block_columns_[first_block_]; }
  Eigen::Index end_column() const { return block_columns_.empty() ? 0 : block_columns_[last_block_]; }

  // acc (length n, the same on every rank on entry) += the sum over every column of the
  // batch: every block's partial, in block order, on every rank. Empty blocks add nothing.
  void sum_all(Eigen::Index n, const RangePartial& partial, Eigen::Ref<Eigen::VectorXd> acc);
  // acc += the sum over `columns` (every rank passes the same list, e.g. a minibatch):
  // the blocks' partials over their members, blocks without members skipped, in block
  // order, on every rank. Within a block, members keep the list's order.
  void sum_over(std::span<const Eigen::Index> columns, Eigen::Index n, const ListPartial& partial,
                Eigen::Ref<Eigen::VectorXd> acc);

 private:
  Eigen::Map<Eigen::MatrixXd> partials(Eigen::Index n);
  void reduce(std::size_t partials, Eigen::Index n, Eigen::Ref<Eigen::VectorXd> acc);
  // The next block's partial, zero; then its addition to acc (one process: at once).
  Eigen::Ref<Eigen::VectorXd> zeroed_partial(Eigen::Map<Eigen::MatrixXd>& p, std::size_t& used);
  void add_partial(Eigen::Ref<Eigen::VectorXd> out, Eigen::Ref<Eigen::VectorXd> acc);

  Communicator* communicator_ = nullptr;
  std::vector<Eigen::Index> block_columns_;  // blocks + 1 column boundaries
  std::size_t first_block_ = 0, last_block_ = 0;
  std::vector<double> buffer_;  // n x (this rank's non-empty blocks), one block in one process
  bool clean_ = true;           // every entry of buffer_ is zero
  std::vector<std::vector<Eigen::Index>> members_;  // per local block, the listed columns
};

}  // namespace pois
