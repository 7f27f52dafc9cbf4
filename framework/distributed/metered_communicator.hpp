// A Communicator that forwards to another and measures it: wall time spent in calls
// (waiting for the other ranks included), calls and bytes this rank sent. pois-mpi
// reports it at the end of a run (docs/performance.md, "MPI runs").
#pragma once

#include <chrono>
#include <cstddef>

#include "distributed/communicator.hpp"

namespace pois {

class MeteredCommunicator final : public Communicator {
 public:
  explicit MeteredCommunicator(Communicator& inner) : inner_(inner) {}
  int rank() const override { return inner_.rank(); }
  int size() const override { return inner_.size(); }
  std::vector<std::string> all_gather(const std::string& local) override {
    const Timer t(*this, local.size());
    return inner_.all_gather(local);
  }
  void all_gather(const std::vector<double>& local, std::vector<double>& all,
                  std::vector<std::size_t>& counts) override {
    const Timer t(*this, local.size() * sizeof(double));
    inner_.all_gather(local, all, counts);
  }
  void broadcast(std::string& bytes, int root) override {
    const Timer t(*this, rank() == root ? bytes.size() : 0);
    inner_.broadcast(bytes, root);
  }
  void ordered_sum(const double* partials, std::size_t n, std::size_t count, double* acc) override {
    const Timer t(*this, n * sizeof(double));
    inner_.ordered_sum(partials, n, count, acc);
  }
  void abandon(const std::string& error) override { inner_.abandon(error); }  // never returns

  double seconds() const { return seconds_; }
  std::size_t calls() const { return calls_; }
  std::size_t bytes_sent() const { return bytes_; }

 private:
  struct Timer {
    Timer(MeteredCommunicator& m, std::size_t bytes) : meter(m), start(std::chrono::steady_clock::now()) {
      ++meter.calls_;
      meter.bytes_ += bytes;
    }
    ~Timer() {
      meter.seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    MeteredCommunicator& meter;
    std::chrono::steady_clock::time_point start;
  };
  Communicator& inner_;
  double seconds_ = 0;
  std::size_t calls_ = 0, bytes_ = 0;
};

}  // namespace pois
