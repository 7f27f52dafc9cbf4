#include "core/regular_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "core/errors.hpp"

namespace pois {

namespace fs = std::filesystem;

namespace {

std::string link_problem(const fs::path& path) {
  std::error_code ec;
  const fs::path target = fs::read_symlink(path, ec);
  return "is a symbolic link" + (ec ? std::string() : " (to " + target.string() + ")") +
         "; pois does not write a run directory's files through links, which would change the file they "
         "point to: remove it";
}

[[noreturn]] void refuse(const fs::path& path, const std::string& problem) {
  throw InputError({path.string(), 0, 0}, problem);
}

}  // namespace

std::string file_type_name(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "a file of unknown type";
}

std::string file_type_problem(mode_t mode) {
  return S_ISREG(mode) ? "" : "is " + file_type_name(mode) + ", not a regular file";
}

std::string special_file_problem(const fs::path& path, Links links) {
  struct stat st {};
  const int rc = links == Links::refuse ? ::lstat(path.c_str(), &st) : ::stat(path.c_str(), &st);
  if (rc != 0) return "";  // absent (or unreadable: the open that follows says why)
  if (S_ISLNK(st.st_mode)) return link_problem(path);
  return file_type_problem(st.st_mode);
}

int open_regular_file(const fs::path& path, int flags, Links links, mode_t mode) {
  // Looked at first, so that nothing but a regular file is ever opened (opening a device
  // can have effects of its own).
  if (const std::string problem = special_file_problem(path, links); !problem.empty()) refuse(path, problem);
  const int fd =
      ::open(path.c_str(), flags | O_CLOEXEC | O_NONBLOCK | (links == Links::refuse ? O_NOFOLLOW : 0), mode);
  if (fd < 0) {
    const int error = errno;
    // Replaced between the look and the open: a link (ELOOP), a FIFO without a reader (ENXIO).
    if (error == ELOOP && links == Links::refuse) refuse(path, link_problem(path));
    if (error == ENXIO || error == EISDIR) {
      struct stat st {};
      if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
        refuse(path, file_type_problem(st.st_mode));
    }
    errno = error;
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const std::string problem = file_type_problem(st.st_mode);
    ::close(fd);
    refuse(path, problem.empty() ? "cannot be examined" : problem);
  }
  // Regular files never block; without the flag the descriptor behaves as a plain open's.
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  return fd;
}

std::string read_regular_file(const fs::path& path, Links links) {
  const int fd = open_regular_file(path, O_RDONLY, links);
  if (fd < 0) refuse(path, std::string("cannot be read: ") + std::strerror(errno));
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw std::runtime_error("cannot read " + path.string() + ": " + std::strerror(error));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

}  // namespace pois
