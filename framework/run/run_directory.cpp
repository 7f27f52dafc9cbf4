#include "run/run_directory.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "checkpoint/atomic_file.hpp"
#include "core/errors.hpp"
#include "core/version.hpp"
#include "pois/params.hpp"

namespace pois {

namespace fs = std::filesystem;

namespace {

std::string json_string(const std::string& s) {
  std::ostringstream os;
  os << '"';
  for (unsigned char c : s) {
    if (c == '"' || c == '\\')
      os << '\\' << c;
    else if (c == '\n')
      os << "\\n";
    else if (c < 0x20)
      os << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
    else
      os << c;
  }
  os << '"';
  return os.str();
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

std::string read_text(const fs::path& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path.string(), 0, 0}, std::string("cannot read the run's ") + what);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

// A file appended to a line at a time with write(2), so a failure reports errno.
class RunDirectory::AppendFile {
 public:
  AppendFile(fs::path path, bool truncate) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (truncate ? O_TRUNC : 0), 0644);
    if (fd_ < 0) fail("open");
  }
  ~AppendFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  void append(const std::string& text) {
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail("write");
      done += static_cast<std::size_t>(n);
    }
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw std::runtime_error(std::string("cannot ") + what + " " + path_.string() + ": " +
                             std::strerror(errno));
  }
  fs::path path_;
  int fd_ = -1;
};

RunDirectory::RunDirectory(fs::path path) : path_(std::move(path)) {
  std::error_code ec;
  fs::create_directories(path_, ec);
  if (ec) throw std::runtime_error("cannot create run directory " + path_.string() + ": " + ec.message());
}

RunDirectory::~RunDirectory() = default;

void RunDirectory::write_manifest(const std::string& toml) {
  write_file_atomically(path() / "manifest.toml", toml);
}

void RunDirectory::open_appending(bool truncate) {
  progress_ = std::make_unique<AppendFile>(path() / "progress.csv", truncate);
  events_ = std::make_unique<AppendFile>(path() / "events.jsonl", truncate);
}

void RunDirectory::start() {
  std::error_code ec;
  // A rerun must not leave the old run's checkpoints to be resumed.
  fs::remove_all(path() / "checkpoints", ec);
  if (ec)
    throw std::runtime_error("cannot remove " + (path() / "checkpoints").string() + ": " + ec.message());
  open_appending(true);
  progress_->append(progress_header() + "\n");
}

void RunDirectory::resume(const Checkpoint& checkpoint) {
  const fs::path csv = path() / "progress.csv";
  const std::string text = read_text(csv, "progress.csv");
  // The header and the checkpoint's rows.
  std::size_t keep = 0, n = 0;
  if ((keep = text.find('\n')) == std::string::npos) throw InputError({csv.string(), 0, 0}, "empty progress.csv");
  ++keep;
  while (n < checkpoint.iteration && keep < text.size()) {
    const std::size_t end = text.find('\n', keep);
    keep = end == std::string::npos ? text.size() : end + 1;
    ++n;
  }
  if (n < checkpoint.iteration)
    throw InputError({csv.string(), 0, 0}, "has " + std::to_string(n) + " rows; the checkpoint needs " +
                                               std::to_string(checkpoint.iteration));
  write_file_atomically(csv, text.substr(0, keep));
  open_appending(false);
}

void RunDirectory::append_row(const IterationRecord& record) {
  progress_->append(format_progress_row(record));
}

void RunDirectory::append_event(const RunEvent& e) {
  events_->append("{\"iteration\": " + std::to_string(e.iteration) +
                  ", \"wall_s\": " + (std::isfinite(e.wall_s) ? format_real(e.wall_s) : "null") +
                  ", \"kind\": " + json_string(e.kind) + ", \"message\": " + json_string(e.message) + "}\n");
}

fs::path RunDirectory::save_checkpoint(const Checkpoint& c) {
  const fs::path p = checkpoint_path(path(), c.measured_iterations);
  write_checkpoint(p, c);
  return p;
}

void RunDirectory::write_summary(const RunSummary& s) {
  std::ostringstream os;
  os << "{\n"
     << "  \"status\": " << json_string(s.status) << ",\n"
     << "  \"version\": " << json_string(version_text()) << ",\n"
     << "  \"experiment\": " << json_string(s.experiment) << ",\n"
     << "  \"iterations\": " << s.iterations << ",\n"
     << "  \"episodes\": " << s.episodes << ",\n"
     << "  \"timesteps\": " << s.timesteps << ",\n"
     << "  \"wall_s\": " << json_number(s.wall_s) << ",\n"
     << "  \"last_return_mean\": " << json_number(s.last_return_mean) << ",\n";
  if (!s.error.empty()) os << "  \"error\": " << json_string(s.error) << ",\n";
  os << "  \"parameters\": [";
  for (Eigen::Index i = 0; i < s.parameters.size(); ++i)
    os << (i ? ", " : "") << json_number(s.parameters[i]);
  os << "]\n}\n";
  write_file_atomically(path() / "summary.json", os.str());
}

}  // namespace pois
