#include "checkpoint/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace pois {

namespace {

// Removes the temporary file (a full disk gets its blocks back) and throws with the OS error.
[[noreturn]] void fail(const std::string& what, const std::filesystem::path& p,
                       const std::filesystem::path& tmp, int fd = -1) {
  const int error = errno;
  if (fd >= 0) ::close(fd);
  ::unlink(tmp.c_str());
  throw std::runtime_error("cannot " + what + " " + p.string() + ": " + std::strerror(error));
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  // A fresh file: whatever a killed writer (or anyone) left under the temporary name, a
  // symbolic link or a FIFO included, is removed rather than written through or blocked on.
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", tmp, tmp);
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("write", tmp, tmp, fd);
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail("sync", tmp, tmp, fd);
  if (::close(fd) != 0) fail("close", tmp, tmp);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("rename onto", path, tmp);
  // The rename itself is durable only once the directory entry is on disk.
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace pois
