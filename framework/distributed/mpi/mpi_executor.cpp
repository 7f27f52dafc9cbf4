#include "mpi_executor.hpp"
#include "distributed/packed_fields.hpp"

#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

namespace pois {

namespace fs = std::filesystem;
using campaign::ChildRun;
using campaign::EndKind;
using campaign::RunEnd;

namespace {

enum Tag : int { tag_run = 401, tag_end = 402, tag_stop = 403, tag_quit = 404 };

void send(const std::string& bytes, int to, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

// A pending message's bytes, received.
std::string receive(const MPI_Status& probed) {
  int n = 0;
  MPI_Get_count(&probed, MPI_CHAR, &n);
  std::string bytes(static_cast<std::size_t>(n), '\0');
  MPI_Recv(bytes.data(), n, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

std::optional<MPI_Status> pending(int from, int tag) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(from, tag, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return std::nullopt;
  return status;
}

std::string text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string pack_end(const RunEnd& e) {
  return pack_fields({std::to_string(e.job), std::to_string(e.resumed),
                      std::to_string(static_cast<int>(e.kind)), std::to_string(e.code), text(e.wall_s),
                      std::to_string(e.usage.ru_utime.tv_sec), std::to_string(e.usage.ru_utime.tv_usec),
                      std::to_string(e.usage.ru_stime.tv_sec), std::to_string(e.usage.ru_stime.tv_usec)});
}

RunEnd unpack_end(const std::string& bytes) {
  const auto f = unpack_fields(bytes);
  if (f.size() != 9) throw std::runtime_error("a damaged campaign message");
  RunEnd e;
  e.job = std::stoull(f[0]);
  e.resumed = f[1] == "1";
  e.kind = static_cast<EndKind>(std::stoi(f[2]));
  e.code = std::stoi(f[3]);
  e.wall_s = std::stod(f[4]);
  e.usage.ru_utime.tv_sec = std::stol(f[5]);
  e.usage.ru_utime.tv_usec = std::stol(f[6]);
  e.usage.ru_stime.tv_sec = std::stol(f[7]);
  e.usage.ru_stime.tv_usec = std::stol(f[8]);
  return e;
}

}  // namespace

MpiExecutor::MpiExecutor(int ranks) : ranks_(ranks), busy_(static_cast<std::size_t>(ranks), false) {}

MpiExecutor::~MpiExecutor() {
  for (int r = 1; r < ranks_; ++r) send("", r, tag_quit);
}

std::size_t MpiExecutor::running() const {
  std::size_t n = local_.running();
  for (int r = 1; r < ranks_; ++r) n += busy_[static_cast<std::size_t>(r)];
  return n;
}

void MpiExecutor::start(std::uint64_t job, const ChildRun& run, const fs::path& log) {
  // Rank 0's own slot first: with 2 ranks both work.
  if (local_.has_room()) return local_.start(job, run, log);
  for (int r = 1; r < ranks_; ++r)
    if (!busy_[static_cast<std::size_t>(r)]) {
      std::vector<std::string> fields{std::to_string(job), run.resume ? "1" : "0", log.string()};
      fields.insert(fields.end(), run.args.begin(), run.args.end());
      send(pack_fields(fields), r, tag_run);
      busy_[static_cast<std::size_t>(r)] = true;
      return;
    }
  throw std::logic_error("MpiExecutor::start with every rank busy");
}

std::optional<RunEnd> MpiExecutor::wait(const std::atomic<bool>& stop, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (stop.load() && !forwarded_) {
      for (int r = 1; r < ranks_; ++r)
        if (busy_[static_cast<std::size_t>(r)]) send("", r, tag_stop);
      forwarded_ = true;
    }
    if (!local_.empty())
      if (auto end = local_.wait(stop, std::chrono::milliseconds(0))) return end;
    if (const auto probed = pending(MPI_ANY_SOURCE, tag_end)) {
      const RunEnd end = unpack_end(receive(*probed));
      busy_[static_cast<std::size_t>(probed->MPI_SOURCE)] = false;
      return end;
    }
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void serve_campaign(const std::atomic<bool>& stop) {
  campaign::ChildPool pool(1);
  std::atomic<bool> asked{false};  // rank 0 asked this rank's run to stop
  for (;;) {
    if (pool.empty()) {
      // Polled with sleeps, not MPI_Probe: Open MPI's blocking probe spins, and an idle rank
      // would take a core from the runs of the other ranks on its node.
      std::optional<MPI_Status> waiting;
      while (!(waiting = pending(0, MPI_ANY_TAG))) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      const MPI_Status probed = *waiting;
      const std::string bytes = receive(probed);
      if (probed.MPI_TAG == tag_quit) return;
      if (probed.MPI_TAG != tag_run) continue;  // a stop for a run that has ended
      const auto f = unpack_fields(bytes);
      ChildRun run;
      run.resume = f[1] == "1";
      run.args.assign(f.begin() + 3, f.end());
      asked = false;
      try {
        pool.start(std::stoull(f[0]), run, f[2]);
      } catch (const std::exception&) {
        RunEnd e;  // reported as a failed start, exit 127 as a shell says it
        e.job = std::stoull(f[0]);
        e.resumed = run.resume;
        e.kind = EndKind::failed;
        e.code = 127;
        send(pack_end(e), 0, tag_end);
      }
      continue;
    }
    if (const auto probed = pending(0, MPI_ANY_TAG)) {
      const std::string bytes = receive(*probed);
      if (probed->MPI_TAG == tag_stop) asked = true;
      if (probed->MPI_TAG == tag_quit) return;  // the pool's destructor stops the child
    }
    const std::atomic<bool>& either = stop.load() ? stop : asked;
    if (auto end = pool.wait(either, std::chrono::milliseconds(20))) send(pack_end(*end), 0, tag_end);
  }
}

}  // namespace pois
