// The processes of a run and what they exchange. A run is one process (`pois`, the
// LocalCommunicator) or K ranks started by mpirun (`pois-mpi`, MpiCommunicator in
// distributed/mpi/, the only code that includes MPI). Every rank runs the same loop in
// lockstep; results are gathered in rank order, so nothing depends on the order in
// which messages arrive.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace pois {

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Every rank's `local` in rank order, on every rank.
  virtual std::vector<std::string> all_gather(const std::string& local) = 0;
  // The ranks' `local` vectors back to back in rank order; counts[r] = rank r's length.
  virtual void all_gather(const std::vector<double>& local, std::vector<double>& all,
                          std::vector<std::size_t>& counts) = 0;
  // Rank `root`'s bytes on every rank.
  virtual void broadcast(std::string& bytes, int root) = 0;
  // The fixed-order sum: acc += p_1 + p_2 + ... (added one at a time, left to right) over
  // every rank's `count` partial vectors of length n (column-major in `partials`), rank 0's
  // first, on every rank. The same bits as one process adding all the partials in turn,
  // for any number of ranks. `acc` must be the same on every rank on entry.
  virtual void ordered_sum(const double* partials, std::size_t n, std::size_t count, double* acc) = 0;
  // This rank failed where the others may be waiting for it inside a collective (an
  // update whose steps stay on their ranks): name the rank and the error, and end every
  // rank (exit 1), since no agreement can be reached. One process: throws RankFailure.
  [[noreturn]] virtual void abandon(const std::string& error);
};

// One process: rank 0 of 1.
class LocalCommunicator final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<std::string> all_gather(const std::string& local) override { return {local}; }
  void all_gather(const std::vector<double>& local, std::vector<double>& all,
                  std::vector<std::size_t>& counts) override {
    all = local;
    counts.assign(1, local.size());
  }
  void broadcast(std::string&, int) override {}
  void ordered_sum(const double* partials, std::size_t n, std::size_t count, double* acc) override {
    for (std::size_t j = 0; j < count; ++j)
      for (std::size_t i = 0; i < n; ++i) acc[i] += partials[j * n + i];
  }
};

// A rank failed: every rank throws this, with the same text, so the run stops everywhere
// and rank 0 records which rank failed and why.
struct RankFailure : std::runtime_error {
  RankFailure(int failed_rank, const std::string& error)
      : std::runtime_error("rank " + std::to_string(failed_rank) + ": " + error), rank(failed_rank) {}
  int rank;
};

// What the ranks agreed on at a synchronisation point.
struct Agreement {
  bool stop = false;  // some rank was asked to stop (SIGINT/SIGTERM)
  int signal = 0;     // the signal that asked the lowest such rank (0: not known)
};

// Collective: every rank passes its error (empty: none), whether it was asked to stop and
// by which signal (0: none or not known). Throws RankFailure naming the lowest failing rank
// on every rank if any failed.
Agreement agree(Communicator& communicator, const std::string& error, bool stop = false, int signal = 0);

}  // namespace pois
