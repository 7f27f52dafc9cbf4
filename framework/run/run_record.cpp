#include "run/run_record.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <sstream>

#include "core/regular_file.hpp"
#include "run/run_lock.hpp"

namespace pois {

namespace fs = std::filesystem;

namespace {

// A regular file's text, a link to one followed (these only read, like plot and eval);
// empty when missing, unreadable or not a regular file (core/regular_file.hpp: a FIFO would
// block the reader, and is never opened).
std::string read_regular(const fs::path& path) {
  try {
    return read_regular_file(path, Links::follow);
  } catch (const std::exception&) {
    return "";
  }
}

// A small JSON reader, enough for summary.json's top level: strings, numbers, literals,
// arrays and objects are skipped whole; a top-level string value can be read.
class Json {
 public:
  explicit Json(const std::string& text) : t_(text) {}

  // The value of the top-level key `key` when it is a string.
  std::optional<std::string> top_string(const std::string& key) {
    space();
    if (!eat('{')) return std::nullopt;
    for (;;) {
      space();
      std::string name;
      if (!string(name)) return std::nullopt;
      space();
      if (!eat(':')) return std::nullopt;
      space();
      if (name == key && at_ < t_.size() && t_[at_] == '"') {
        std::string value;
        if (!string(value)) return std::nullopt;
        return value;
      }
      if (!skip_value()) return std::nullopt;
      space();
      if (eat(',')) continue;
      return std::nullopt;  // '}' or damage: the key is not there
    }
  }

 private:
  void space() {
    while (at_ < t_.size() && (t_[at_] == ' ' || t_[at_] == '\n' || t_[at_] == '\t' || t_[at_] == '\r'))
      ++at_;
  }
  bool eat(char c) {
    if (at_ < t_.size() && t_[at_] == c) return ++at_, true;
    return false;
  }
  bool string(std::string& out) {
    if (!eat('"')) return false;
    while (at_ < t_.size()) {
      const char c = t_[at_++];
      if (c == '"') return true;
      if (c == '\\') {
        if (at_ >= t_.size()) return false;
        const char e = t_[at_++];
        if (e == 'n')
          out += '\n';
        else if (e == 'u')
          at_ += 4, out += '?';  // summary.json escapes only control characters this way
        else
          out += e;
        continue;
      }
      out += c;
    }
    return false;
  }
  bool skip_value() {
    if (at_ >= t_.size()) return false;
    const char c = t_[at_];
    if (c == '"') {
      std::string ignored;
      return string(ignored);
    }
    if (c == '[' || c == '{') {
      const char close = c == '[' ? ']' : '}';
      ++at_;
      space();
      if (eat(close)) return true;
      for (;;) {
        space();
        if (c == '{') {
          std::string ignored;
          if (!string(ignored)) return false;
          space();
          if (!eat(':')) return false;
          space();
        }
        if (!skip_value()) return false;
        space();
        if (eat(close)) return true;
        if (!eat(',')) return false;
      }
    }
    const std::size_t start = at_;
    while (at_ < t_.size() && t_[at_] != ',' && t_[at_] != '}' && t_[at_] != ']' && t_[at_] != ' ' &&
           t_[at_] != '\n')
      ++at_;
    return at_ > start;
  }

  const std::string& t_;
  std::size_t at_ = 0;
};

}  // namespace

std::optional<RunStatus> read_run_status(const fs::path& run) {
  const std::string text = read_regular(run / "summary.json");
  const auto status = Json(text).top_string("status");
  if (!status) return std::nullopt;
  if (*status == "running") return RunStatus::running;
  if (*status == "complete") return RunStatus::complete;
  if (*status == "interrupted") return RunStatus::interrupted;
  if (*status == "failed") return RunStatus::failed;
  return std::nullopt;
}

std::size_t read_progress_rows(const fs::path& run,
                               const std::function<bool(const IterationRecord&)>& visit) {
  const std::string text = read_regular(run / "progress.csv");
  const std::size_t header_end = text.find('\n');
  const std::string common = progress_header();
  if (header_end == std::string::npos || text.compare(0, common.size(), common) != 0) return 0;
  // The algorithm's own columns (ExtraColumns) follow the common ones; this reader does not
  // know the algorithm, so it takes their names from the header and their cells as numbers.
  ExtraColumns extra;
  if (header_end > common.size()) {
    if (text[common.size()] != ',') return 0;
    std::size_t at = common.size() + 1;
    for (;;) {
      const std::size_t comma = std::min(text.find(',', at), header_end);
      extra.push_back({text.substr(at, comma - at), "", false});
      if (comma == header_end) break;
      at = comma + 1;
    }
    if (!check_extra_columns(extra).empty()) return 0;
  } else if (header_end != common.size()) {
    return 0;
  }
  std::size_t rows = 0, episodes = 0, timesteps = 0;
  for (std::size_t at = header_end + 1; at < text.size();) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) break;
    IterationRecord r;
    std::string why;
    if (!parse_progress_row(std::string_view(text).substr(at, end - at), r, why, extra) ||
        r.iteration != rows + 1 || r.episodes < episodes || r.timesteps < timesteps)
      break;
    ++rows;
    episodes = r.episodes, timesteps = r.timesteps;
    if (visit && !visit(r)) break;
    at = end + 1;
  }
  return rows;
}

LockHolder lock_holder(const fs::path& run, bool probe) {
  LockHolder h;
  const fs::path path = run / RunLock::file_name;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) return h;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return h;
  }
  std::string text(4096, '\0');
  const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
  text.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  RunLock::parse_holder(text, h.pid, h.command);
  if (!probe) {
    h.held = h.pid != 0;
  } else if (::flock(fd, LOCK_SH | LOCK_NB) == 0) {
    ::flock(fd, LOCK_UN);
  } else {
    h.held = errno == EWOULDBLOCK;
  }
  ::close(fd);
  return h;
}

}  // namespace pois
