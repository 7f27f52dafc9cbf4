// Streams of the algorithms' own random draws, Rng::derive(seed, iteration, index, stream),
// kept apart from the sampler's (pois::Rng::Stream, 1 to 5).
#pragma once

#include <cstdint>

namespace pois {

inline constexpr std::uint64_t minibatch_stream = 101;  // PPO's shuffles; index = epoch
inline constexpr std::uint64_t critic_stream = 102;     // a value function's fit; index 0

}  // namespace pois
