#include "pois/batch_layout.hpp"

#include <algorithm>

namespace pois {

std::size_t block_start(std::size_t episodes, std::size_t block) {
  const std::size_t blocks = std::min(episodes, max_batch_blocks);
  return blocks == 0 ? 0 : episodes * block / blocks;
}

BatchLayout batch_layout(std::size_t episodes, int rank, int ranks) {
  BatchLayout l;
  l.blocks = std::min(episodes, max_batch_blocks);
  const auto r = static_cast<std::size_t>(rank), k = static_cast<std::size_t>(ranks);
  l.first_block = l.blocks * r / k;
  l.last_block = l.blocks * (r + 1) / k;
  l.first_episode = block_start(episodes, l.first_block);
  l.last_episode = block_start(episodes, l.last_block);
  return l;
}

}  // namespace pois
