// How a batch's episodes are split over the ranks of a distributed run, and the fixed
// order of every sum over its steps. The N episodes form min(N, 64) blocks of consecutive
// episodes (sizes differing by at most one); rank r of K holds blocks
// [r B / K, (r + 1) B / K). A sum over the batch's steps is the sum of the blocks'
// partial sums in block order, each block's partial computed the same way whatever the
// rank that holds it, so results do not depend on the number of ranks (nor threads).
// More than 64 ranks leave some ranks without episodes.
#pragma once

#include <cstddef>
#include <vector>
#include "pois/component.hpp"  // POIS_API

namespace pois {

inline constexpr std::size_t max_batch_blocks = 64;

struct BatchLayout {
  std::size_t blocks = 0;                           // B = min(N, 64)
  std::size_t first_block = 0, last_block = 0;      // this rank's blocks
  std::size_t first_episode = 0, last_episode = 0;  // this rank's episodes
};

// The first episode of block b of a batch of `episodes` (b = B: the end).
POIS_API std::size_t block_start(std::size_t episodes, std::size_t block);
POIS_API BatchLayout batch_layout(std::size_t episodes, int rank, int ranks);

}  // namespace pois
