// The Communicator over MPI_COMM_WORLD (Open MPI's C API). MpiSession initialises MPI
// for the process's lifetime; abort() ends every rank when a failure cannot reach the
// others through a collective.
#pragma once

#include "distributed/communicator.hpp"

namespace pois {

class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  // Ends all ranks with `code` (MPI_Abort); for failures outside the lockstep points.
  [[noreturn]] static void abort(int code);
};

class MpiCommunicator final : public Communicator {
 public:
  MpiCommunicator();
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::string> all_gather(const std::string& local) override;
  void all_gather(const std::vector<double>& local, std::vector<double>& all,
                  std::vector<std::size_t>& counts) override;
  void broadcast(std::string& bytes, int root) override;
  // A chain: rank r receives the running sum from rank r - 1, adds its partials and
  // passes it on; the last rank broadcasts the total. K - 1 messages of n doubles in
  // sequence, then one broadcast.
  void ordered_sum(const double* partials, std::size_t n, std::size_t count, double* acc) override;
  [[noreturn]] void abandon(const std::string& error) override;

 private:
  int rank_ = 0, size_ = 1;
  std::vector<int> counts_, displacements_;
};

}  // namespace pois
