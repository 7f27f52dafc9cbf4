#include "pois/algorithms/block_sums.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "pois/batch_layout.hpp"

namespace pois {

void BlockSums::set_layout(const Batch& batch, Communicator* communicator) {
  communicator_ = communicator;
  const std::size_t n = batch.episodes();
  const BatchLayout l =
      communicator ? batch_layout(n, communicator->rank(), communicator->size()) : batch_layout(n, 0, 1);
  block_columns_.resize(l.blocks + 1);
  for (std::size_t b = 0; b <= l.blocks; ++b)
    block_columns_[b] = static_cast<Eigen::Index>(batch.offsets[block_start(n, b)]);
  first_block_ = l.first_block;
  last_block_ = l.last_block;
  members_.resize(last_block_ - first_block_);
}

std::size_t BlockSums::block_of(Eigen::Index column) const {
  if (blocks() == 0 || column < 0 || column >= block_columns_.back())
    throw std::out_of_range("block sums: column " + std::to_string(column) + " is outside the batch");
  // The last boundary <= column; empty blocks (none with N >= 1 episode of >= 1 step) are skipped.
  const auto it = std::upper_bound(block_columns_.begin(), block_columns_.end(), column);
  return static_cast<std::size_t>(it - block_columns_.begin()) - 1;
}

Eigen::Map<Eigen::MatrixXd> BlockSums::partials(Eigen::Index n) {
  // One process adds each block's partial as soon as it is made (the same additions in
  // the same order as the ranks' chain), so one cache-resident vector serves every block.
  const std::size_t columns = communicator_ ? last_block_ - first_block_ : 1;
  const std::size_t size = static_cast<std::size_t>(n) * columns;
  if (buffer_.size() < size) buffer_.resize(size);  // grow-only; new entries are zero
  return Eigen::Map<Eigen::MatrixXd>(buffer_.data(), n, static_cast<Eigen::Index>(columns));
}

void BlockSums::reduce(std::size_t partials, Eigen::Index n, Eigen::Ref<Eigen::VectorXd> acc) {
  if (communicator_)
    communicator_->ordered_sum(buffer_.data(), static_cast<std::size_t>(n), partials, acc.data());
}

Eigen::Ref<Eigen::VectorXd> BlockSums::zeroed_partial(Eigen::Map<Eigen::MatrixXd>& p, std::size_t& used) {
  if (communicator_) {
    clean_ = false;  // the partials stay in the buffer for reduce()
    auto out = p.col(static_cast<Eigen::Index>(used++));
    out.setZero();
    return out;
  }
  // One process keeps its buffer zero between blocks (add_partial clears what it adds), so
  // a block costs one pass over the sum besides its own work. A partial that threw, or a
  // ranked sum before, leaves it dirty: then it is cleared whole.
  if (!clean_) std::fill(buffer_.begin(), buffer_.end(), 0.0);
  clean_ = false;
  return p.col(0);
}

void BlockSums::add_partial(Eigen::Ref<Eigen::VectorXd> out, Eigen::Ref<Eigen::VectorXd> acc) {
  if (communicator_) return;  // summed by reduce(), in block order across ranks
  double* a = acc.data();
  double* o = out.data();
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    a[i] += o[i];
    o[i] = 0.0;
  }
  clean_ = true;
}

void BlockSums::sum_all(Eigen::Index n, const RangePartial& partial, Eigen::Ref<Eigen::VectorXd> acc) {
  if (acc.size() != n) throw std::invalid_argument("block sums: the accumulator's length is not the sum's");
  Eigen::Map<Eigen::MatrixXd> p = partials(n);
  std::size_t used = 0;
  for (std::size_t b = first_block_; b < last_block_; ++b) {
    const Eigen::Index first = block_columns_[b], count = block_columns_[b + 1] - first;
    if (count == 0) continue;
    Eigen::Ref<Eigen::VectorXd> out = zeroed_partial(p, used);
    partial(first, count, out);
    add_partial(out, acc);
  }
  reduce(used, n, acc);
}

void BlockSums::sum_over(std::span<const Eigen::Index> columns, Eigen::Index n, const ListPartial& partial,
                         Eigen::Ref<Eigen::VectorXd> acc) {
  if (acc.size() != n) throw std::invalid_argument("block sums: the accumulator's length is not the sum's");
  for (auto& m : members_) m.clear();
  for (const Eigen::Index c : columns) {
    const std::size_t b = block_of(c);
    if (b >= first_block_ && b < last_block_) members_[b - first_block_].push_back(c);
  }
  Eigen::Map<Eigen::MatrixXd> p = partials(n);
  std::size_t used = 0;
  for (const auto& m : members_) {
    if (m.empty()) continue;
    Eigen::Ref<Eigen::VectorXd> out = zeroed_partial(p, used);
    partial(std::span<const Eigen::Index>(m), out);
    add_partial(out, acc);
  }
  reduce(used, n, acc);
}

}  // namespace pois
