// A campaign's runs over the ranks of an MPI job (`pois-mpi sweep|study`). Rank 0 plans and
// decides (campaign.hpp) and hands each run to a free rank, itself included; every rank
// runs its run as an ordinary one-process `pois` child (child_pool.hpp), so each run is the
// same process, with the same numbers and cost record, as under `pois study`. Messages are
// small: a run's command line out, its exit status and times back.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <vector>

#include "campaign/child_pool.hpp"
#include "campaign/executor.hpp"

namespace pois {

class MpiExecutor final : public campaign::Executor {
 public:
  // On rank 0 of `ranks` ranks, which all call serve_campaign() meanwhile.
  explicit MpiExecutor(int ranks);
  // Tells every other rank to end serve_campaign() (also when the campaign was left by an
  // exception): no rank waits forever.
  ~MpiExecutor() override;
  MpiExecutor(const MpiExecutor&) = delete;
  MpiExecutor& operator=(const MpiExecutor&) = delete;

  std::size_t slots() const override { return static_cast<std::size_t>(ranks_); }
  std::size_t running() const override;
  void start(std::uint64_t job, const campaign::ChildRun& run, const std::filesystem::path& log) override;
  std::optional<campaign::RunEnd> wait(const std::atomic<bool>& stop,
                                       std::chrono::milliseconds timeout) override;

 private:
  int ranks_;
  campaign::ChildPool local_{1};
  std::vector<bool> busy_;  // per rank 1 .. K - 1
  bool forwarded_ = false;
};

// Ranks 1 .. K - 1: runs what rank 0 hands out, one at a time, until rank 0 says the
// campaign is over. `stop` (this rank's SIGINT/SIGTERM) is passed to its child.
void serve_campaign(const std::atomic<bool>& stop);

}  // namespace pois
