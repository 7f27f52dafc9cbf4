#include "mpi_communicator.hpp"
#include <cstdio>

#include <mpi.h>

#include <climits>
#include <cstdlib>
#include <stdexcept>

namespace pois {

namespace {

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(rc, text, &length);
    throw std::runtime_error(std::string(what) + ": " + std::string(text, static_cast<std::size_t>(length)));
  }
}

int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error("MPI message larger than 2^31 elements");
  return static_cast<int>(n);
}

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  // Only the calling thread talks to MPI; the worker threads never do.
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  // Errors come back as codes (and become exceptions) instead of ending the process.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
}

MpiSession::~MpiSession() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

void MpiSession::abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

MpiCommunicator::MpiCommunicator() {
  check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
  counts_.resize(static_cast<std::size_t>(size_));
  displacements_.resize(static_cast<std::size_t>(size_));
}

std::vector<std::string> MpiCommunicator::all_gather(const std::string& local) {
  int n = as_count(local.size());
  check(MPI_Allgather(&n, 1, MPI_INT, counts_.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Allgather");
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts_.size(); ++r) {
    displacements_[r] = as_count(total);
    total += static_cast<std::size_t>(counts_[r]);
  }
  std::string all(total, '\0');
  check(MPI_Allgatherv(local.data(), n, MPI_CHAR, all.data(), counts_.data(), displacements_.data(), MPI_CHAR,
                       MPI_COMM_WORLD),
        "MPI_Allgatherv");
  std::vector<std::string> out(counts_.size());
  for (std::size_t r = 0; r < counts_.size(); ++r)
    out[r] = all.substr(static_cast<std::size_t>(displacements_[r]), static_cast<std::size_t>(counts_[r]));
  return out;
}

void MpiCommunicator::all_gather(const std::vector<double>& local, std::vector<double>& all,
                                 std::vector<std::size_t>& counts) {
  int n = as_count(local.size());
  check(MPI_Allgather(&n, 1, MPI_INT, counts_.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Allgather");
  std::size_t total = 0;
  counts.resize(counts_.size());
  for (std::size_t r = 0; r < counts_.size(); ++r) {
    displacements_[r] = as_count(total);
    counts[r] = static_cast<std::size_t>(counts_[r]);
    total += counts[r];
  }
  all.resize(total);
  check(MPI_Allgatherv(local.data(), n, MPI_DOUBLE, all.data(), counts_.data(), displacements_.data(),
                       MPI_DOUBLE, MPI_COMM_WORLD),
        "MPI_Allgatherv");
}

void MpiCommunicator::broadcast(std::string& bytes, int root) {
  unsigned long long n = bytes.size();
  check(MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, MPI_COMM_WORLD), "MPI_Bcast");
  bytes.resize(static_cast<std::size_t>(n));
  check(MPI_Bcast(bytes.data(), as_count(bytes.size()), MPI_CHAR, root, MPI_COMM_WORLD), "MPI_Bcast");
}

void MpiCommunicator::ordered_sum(const double* partials, std::size_t n, std::size_t count, double* acc) {
  const int length = as_count(n);
  if (rank_ > 0)
    check(MPI_Recv(acc, length, MPI_DOUBLE, rank_ - 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  for (std::size_t j = 0; j < count; ++j)
    for (std::size_t i = 0; i < n; ++i) acc[i] += partials[j * n + i];
  if (rank_ + 1 < size_) check(MPI_Send(acc, length, MPI_DOUBLE, rank_ + 1, 0, MPI_COMM_WORLD), "MPI_Send");
  check(MPI_Bcast(acc, length, MPI_DOUBLE, size_ - 1, MPI_COMM_WORLD), "MPI_Bcast");
}

void MpiCommunicator::abandon(const std::string& error) {
  std::fprintf(
      stderr,
      "pois-mpi: rank %d: %s\npois-mpi: rank %d failed inside a collective update; stopping every rank "
      "(the last checkpoint is whole)\n",
      rank_, error.c_str(), rank_);
  std::fflush(stderr);
  MpiSession::abort(1);
}

}  // namespace pois
