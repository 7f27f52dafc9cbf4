#include "run/run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "core/errors.hpp"
#include "core/regular_file.hpp"

namespace pois {

namespace fs = std::filesystem;

namespace {

std::string read_all(int fd) {
  std::string text;
  char buf[256];
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    at += n;
    if (text.size() > 4096) break;
  }
  return text;
}

}  // namespace

void RunLock::parse_holder(const std::string& text, long& pid, std::string& command) {
  pid = 0;
  command.clear();
  std::size_t i = 0;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9' && pid < 1000000000L)
    pid = pid * 10 + (text[i++] - '0');
  if (i < text.size() && text[i] == ' ') command = text.substr(i + 1, text.find('\n', i) - i - 1);
}

RunLock RunLock::acquire(const fs::path& directory, const std::string& command) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw std::runtime_error("cannot create " + directory.string() + ": " + ec.message());
  const fs::path path = directory / file_name;
  RunLock lock;
  lock.directory_ = directory;
  // Never through a symbolic link (the truncation below would empty the file it points to)
  // nor on a FIFO or device: InputError naming the file.
  lock.fd_ = open_regular_file(path, O_RDWR | O_CREAT, Links::refuse);
  if (lock.fd_ < 0) throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  if (::flock(lock.fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    if (error != EWOULDBLOCK) {
      ::close(lock.fd_);
      lock.fd_ = -1;
      throw std::runtime_error("cannot lock " + path.string() + ": " + std::strerror(error));
    }
    // The holder writes its pid right after taking the lock; give it a moment.
    long pid = 0;
    std::string holder;
    for (int i = 0; i < 50 && pid == 0; ++i) {
      parse_holder(read_all(lock.fd_), pid, holder);
      if (pid == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    // Closed unlocked and untouched: the file is the holder's.
    ::close(lock.fd_);
    lock.fd_ = -1;
    throw InputError({directory.string(), 0, 0},
                     "in use by " +
                         (pid ? "pois process " + std::to_string(pid) : std::string("another pois process")) +
                         (holder.empty() ? "" : " (" + holder + ")") +
                         "; one process at a time writes a run directory: wait for it to end or stop it");
  }
  parse_holder(read_all(lock.fd_), lock.stale_pid_, lock.stale_command_);
  const std::string mine = std::to_string(::getpid()) + " " + command + "\n";
  if (::ftruncate(lock.fd_, 0) != 0 ||
      ::pwrite(lock.fd_, mine.data(), mine.size(), 0) != static_cast<ssize_t>(mine.size()))
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
  return lock;
}

RunLock::RunLock(RunLock&& other) noexcept
    : fd_(other.fd_),
      directory_(std::move(other.directory_)),
      stale_pid_(other.stale_pid_),
      stale_command_(std::move(other.stale_command_)) {
  other.fd_ = -1;
}

RunLock& RunLock::operator=(RunLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = other.fd_;
    other.fd_ = -1;
    directory_ = std::move(other.directory_);
    stale_pid_ = other.stale_pid_;
    stale_command_ = std::move(other.stale_command_);
  }
  return *this;
}

RunLock::~RunLock() {
  release();
}

void RunLock::release() noexcept {
  if (fd_ < 0) return;
  // Emptied first: a pid left in the file means its holder did not get here. The file
  // itself stays; removing it would let two processes lock two different files.
  [[maybe_unused]] const int ignored = ::ftruncate(fd_, 0);
  ::close(fd_);  // drops the flock
  fd_ = -1;
}

}  // namespace pois
