// Run checkpoints: everything a run needs to continue exactly where it stopped. Every
// random draw derives from (seed, iteration, episode), so the parameters, the algorithm's
// state across iterations (Algorithm::state(); none for POIS), the iteration counter and
// the cumulative counters are the whole state.
//
// Format (text, version 1), one "key value" per line, see docs/workflow.md:
//   pois-checkpoint 1
//   algorithm p-pois                 behaviour parameter-based
//   manifest_fingerprint <16 hex>    (FNV-1a of the result-defining part of the manifest)
//   iteration k                      (updated iterations; progress.csv rows 1..k are final)
//   measured_iterations m            (rows written when saved: k, or k + 1 at the end of a run)
//   episodes, timesteps, wall_s      (cumulative through row k)
//   rng_seed s, rng_next_iteration k (the generator state: Rng::derive(s, k, episode, stream))
//   optimizer_state none | m, then m lines  (Algorithm::state(): what the baselines keep
//                                    across batches, e.g. Adam's moments and the critic's fit;
//                                    none for POIS, whose step rules restart every phase)
//   parameters n, then n lines       (std::to_chars shortest round-trip: reads back bit-exactly)
//   end <bytes> <fnv1a64>            (length and checksum of everything before this line)
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pois {

struct Checkpoint {
  static constexpr int format_version = 1;
  std::string algorithm;  // [algorithm] name
  std::string behaviour;  // "parameter-based" or "action-based"
  std::uint64_t manifest_fingerprint = 0;
  std::size_t iteration = 0;
  std::size_t measured_iterations = 0;
  std::size_t episodes = 0, timesteps = 0;
  double wall_s = 0;
  std::uint64_t rng_seed = 0;
  Eigen::VectorXd parameters;
  Eigen::VectorXd algorithm_state;  // Algorithm::state(), empty for none
};

std::uint64_t fnv1a64(const std::string& bytes);

std::string format_checkpoint(const Checkpoint& c);
// Throws InputError (origin: the file name) for a truncated, corrupted, or foreign file,
// or one of another format version.
Checkpoint parse_checkpoint(const std::string& text, const std::string& origin);

// Atomic (temporary file, fsync, rename).
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c);
Checkpoint read_checkpoint(const std::filesystem::path& path);

// A run directory's checkpoints: <dir>/checkpoints/iteration-<k>.ckpt.
std::filesystem::path checkpoint_path(const std::filesystem::path& run_directory, std::size_t iteration);
// The one with the highest iteration; empty when there is none.
std::filesystem::path latest_checkpoint(const std::filesystem::path& run_directory);
// All of them, by iteration (lowest first).
std::vector<std::filesystem::path> checkpoints(const std::filesystem::path& run_directory);

}  // namespace pois
