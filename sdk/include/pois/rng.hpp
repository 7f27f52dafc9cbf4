// The one random generator of the framework. Every draw of a run derives from
// (seed, iteration, episode, stream), so results do not depend on thread counts.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace pois {

// Complete generator state, for checkpoints.
struct RngState {
  std::array<std::uint64_t, 4> words{};
  bool has_spare = false;
  double spare = 0.0;
};

// xoshiro256** (Blackman and Vigna) seeded through splitmix64; normals by the polar method
// with the second variate cached. Implemented here in full so every platform and
// standard library draws the same numbers.
class Rng {
 public:
  // Named streams keep draws of different purposes apart within an episode.
  enum Stream : std::uint64_t {
    environment = 1,
    policy = 2,
    parameters = 3,
    evaluation = 4,
    initialization = 5
  };

  Rng() : Rng(0) {}
  explicit Rng(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& w : state_.words) w = splitmix64(x);
  }
  static Rng derive(std::uint64_t seed, std::uint64_t iteration, std::uint64_t episode,
                    std::uint64_t stream) {
    std::uint64_t h = splitmix_mix(seed ^ 0x9e3779b97f4a7c15ULL);
    h = splitmix_mix(h ^ (iteration + 0x632be59bd9b4e019ULL));
    h = splitmix_mix(h ^ (episode + 0x85157af5ULL));
    h = splitmix_mix(h ^ (stream * 0xd6e8feb86659fd93ULL));
    return Rng(h);
  }

  std::uint64_t next() {
    auto& s = state_.words;
    const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
    const std::uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() {
    if (state_.has_spare) {
      state_.has_spare = false;
      return state_.spare;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    state_.spare = v * f;
    state_.has_spare = true;
    return u * f;
  }
  double normal(double mean, double stddev) { return mean + stddev * normal(); }

  const RngState& state() const { return state_; }
  void set_state(const RngState& s) { state_ = s; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix_mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  static std::uint64_t splitmix64(std::uint64_t& x) { return splitmix_mix(x += 0x9e3779b97f4a7c15ULL); }
  RngState state_;
};

}  // namespace pois
