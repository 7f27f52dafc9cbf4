#include "run/run_directory.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "checkpoint/atomic_file.hpp"
#include "core/errors.hpp"
#include "core/regular_file.hpp"
#include "core/version.hpp"
#include "pois/params.hpp"
#include "run/batch_file.hpp"

namespace pois {

namespace fs = std::filesystem;

namespace {

constexpr const char* reserve_name = "pois.reserve";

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

// The files a run writes in its directory, and its two directories of files. Each must be
// a regular file (a directory) or absent: a symbolic link would make the run write the file
// it points to, and a FIFO or device would block it.
constexpr const char* run_files[] = {"manifest.toml", "progress.csv", "events.jsonl", "summary.json",
                                     reserve_name};
constexpr const char* run_subdirectories[] = {"checkpoints", "batches"};

void check_subdirectory(const fs::path& dir) {
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) return;
  if (S_ISLNK(st.st_mode)) throw InputError({dir.string(), 0, 0}, special_file_problem(dir, Links::refuse));
  if (!S_ISDIR(st.st_mode))
    throw InputError({dir.string(), 0, 0}, "is " + file_type_name(st.st_mode) + ", not a directory");
}

// Refuses (InputError naming it) any of the run's files that is a link or not regular, and
// any checkpoint that is: checked before the run changes anything in the directory.
void check_run_files(const fs::path& dir) {
  for (const char* name : run_files)
    if (const std::string problem = special_file_problem(dir / name, Links::refuse); !problem.empty())
      throw InputError({(dir / name).string(), 0, 0}, problem);
  for (const char* name : run_subdirectories) check_subdirectory(dir / name);
  for (const fs::path& c : checkpoints(dir))
    if (const std::string problem = special_file_problem(c, Links::refuse); !problem.empty())
      throw InputError({c.string(), 0, 0}, problem);
}

std::string plural(std::size_t n, const char* one) {
  return std::to_string(n) + " " + one + (n == 1 ? "" : "s");
}

}  // namespace

// A file appended to a line at a time with write(2), so a failure reports errno.
class RunDirectory::AppendFile {
 public:
  AppendFile(fs::path path, bool truncate) : path_(std::move(path)) {
    fd_ = open_regular_file(path_, O_WRONLY | O_CREAT | O_APPEND | (truncate ? O_TRUNC : 0), Links::refuse);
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

RunDirectory::RunDirectory(RunLock lock) : lock_(std::move(lock)) {
  check_run_files(path());
}

RunDirectory::~RunDirectory() {
  release_space();
}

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
  remove_batches_after(0);
  open_appending(true);
  progress_->append(progress_header(extra_) + "\n");
}

void RunDirectory::remove_batches_after(std::size_t kept) {
  const fs::path dir = path() / "batches";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    std::size_t k = 0;
    // iteration-<k>.csv, and temporary files an interrupted write left (<name>.tmp).
    if (name.rfind("iteration-", 0) != 0 || std::sscanf(name.c_str(), "iteration-%zu.csv", &k) != 1) continue;
    const bool temporary = name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0;
    if (k > kept || temporary) stale.push_back(entry.path());
  }
  for (const auto& p : stale)
    if (!fs::remove(p, ec) && ec)
      throw std::runtime_error("cannot remove " + p.string() + ": " + ec.message());
}

void RunDirectory::write_batch(const IterationRecord& record, const Batch& batch,
                               std::string_view algorithm) {
  const fs::path dir = path() / "batches";
  check_subdirectory(dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  write_file_atomically(dir / batch_file_name(record.iteration), format_batch_file(record, batch, algorithm));
}

ResumePoint RunDirectory::resume(const Checkpoint& latest, const fs::path& latest_path) {
  const fs::path csv = path() / "progress.csv";
  const std::string text = read_regular_file(csv, Links::refuse);
  const std::size_t header_end = text.find('\n');
  // A run written before its algorithm declared columns of its own (before algorithms were
  // plugins) has the common header only: it goes on without them, so that its rows stay
  // of one shape.
  if (header_end != std::string::npos && !extra_.empty() &&
      text.compare(0, header_end, progress_header()) == 0)
    extra_.clear();
  if (header_end == std::string::npos || text.compare(0, header_end, progress_header(extra_)) != 0)
    throw InputError({csv.string(), 1, 1},
                     "the first line is not the progress.csv header of this pois; "
                     "the run cannot be resumed");

  // The whole rows, in order: each ends with a line end, parses, and continues the count.
  struct Row {
    std::size_t end;  // offset after its line end
    std::size_t episodes, timesteps;
  };
  std::vector<Row> rows;
  std::string damage;  // the first row that is not whole, and why
  std::uint32_t damage_line = 0;
  for (std::size_t at = header_end + 1; at < text.size();) {
    const std::size_t row = rows.size() + 1;
    const std::string where = "row " + std::to_string(row) + " (line " + std::to_string(row + 1) + ")";
    const std::size_t end = text.find('\n', at);
    IterationRecord r;
    std::string why;
    if (end == std::string::npos)
      damage = where + " is cut short (no line end)";
    else if (!parse_progress_row(std::string_view(text).substr(at, end - at), r, why, extra_))
      damage = where + " is damaged (" + why + ")";
    else if (r.iteration != row)
      damage = where + " is damaged (its iteration is " + std::to_string(r.iteration) + ")";
    else if (!rows.empty() && (r.episodes < rows.back().episodes || r.timesteps < rows.back().timesteps))
      damage = where + " is damaged (its episodes or timesteps count down)";
    if (!damage.empty()) {
      damage_line = static_cast<std::uint32_t>(row + 1);
      break;
    }
    rows.push_back({end + 1, r.episodes, r.timesteps});
    at = end + 1;
  }
  // The run's checkpoints (oldest first; unreadable or foreign ones are not candidates):
  // each pins the episodes and timesteps of its row, so a row that disagrees with one is
  // damaged, and so is every row after it.
  struct Saved {
    fs::path path;
    Checkpoint checkpoint;
  };
  std::vector<Saved> saved;
  const auto all = checkpoints(path());
  for (const auto& p : all) {
    if (p == latest_path) {
      saved.push_back({p, latest});
      continue;
    }
    try {
      Checkpoint c = read_checkpoint(p);
      if (c.manifest_fingerprint == latest.manifest_fingerprint && c.algorithm == latest.algorithm &&
          c.parameters.size() == latest.parameters.size() &&
          c.measured_iterations < latest.measured_iterations)
        saved.push_back({p, std::move(c)});
    } catch (const InputError&) {
    }
  }
  for (const auto& [p, c] : saved) {
    if (c.iteration == 0 || c.iteration > rows.size()) continue;
    const Row& row = rows[c.iteration - 1];
    if (row.episodes != c.episodes || row.timesteps != c.timesteps) {
      damage = "row " + std::to_string(c.iteration) + " (line " + std::to_string(c.iteration + 1) +
               ") is damaged (its episodes and timesteps, " + std::to_string(row.episodes) + " and " +
               std::to_string(row.timesteps) + ", are not the " + std::to_string(c.episodes) + " and " +
               std::to_string(c.timesteps) + " " + p.filename().string() + " records)";
      damage_line = static_cast<std::uint32_t>(c.iteration + 1);
      rows.resize(c.iteration - 1);
      break;
    }
  }

  ResumePoint point;
  point.checkpoint = latest;
  point.path = latest_path;
  if (latest.iteration > rows.size()) {
    const std::string problem = (damage.empty() ? "it has " + plural(rows.size(), "row") : damage) + "; " +
                                latest_path.filename().string() + " needs rows 1 to " +
                                std::to_string(latest.iteration);
    // The latest earlier checkpoint whose rows are whole.
    auto chosen = saved.rbegin();
    while (chosen != saved.rend() && chosen->checkpoint.iteration > rows.size()) ++chosen;
    if (chosen == saved.rend())
      throw InputError({csv.string(), damage_line, 0},
                       problem +
                           ", and no earlier checkpoint has whole rows; the run cannot be resumed "
                           "(start it again with pois run --force)");
    point.checkpoint = chosen->checkpoint;
    point.path = chosen->path;
    // The later checkpoints point at rows that are gone; the resumed run writes them again.
    std::string removed;
    for (auto p = std::find(all.begin(), all.end(), point.path) + 1; p != all.end(); ++p) {
      std::error_code ec;
      fs::remove(*p, ec);
      removed += (removed.empty() ? "" : ", ") + p->filename().string();
    }
    point.repairs.push_back("progress.csv: " + problem + "; continued from " +
                            point.path.filename().string() +
                            ", the latest checkpoint whose rows are whole, and removed " + removed);
  } else if (!damage.empty()) {
    point.repairs.push_back("progress.csv: " + damage + ", after the " + plural(latest.iteration, "row") +
                            " of " + latest_path.filename().string() + "; cut back to them");
  }
  const std::size_t k = point.checkpoint.iteration;
  point.recomputed_rows = rows.size() - k;
  const std::size_t keep = k == 0 ? header_end + 1 : rows[k - 1].end;
  if (keep != text.size()) write_file_atomically(csv, text.substr(0, keep));

  // events.jsonl: a run killed while appending may leave half a line.
  const fs::path log = path() / "events.jsonl";
  std::error_code ec;
  if (fs::exists(log, ec)) {
    const std::string events = read_regular_file(log, Links::refuse);
    if (!events.empty() && events.back() != '\n') {
      const std::size_t last = events.rfind('\n');
      write_file_atomically(log, last == std::string::npos ? std::string() : events.substr(0, last + 1));
      point.repairs.push_back("events.jsonl: its last line was cut short; removed it");
    }
  }
  remove_batches_after(k);
  open_appending(false);
  return point;
}

void RunDirectory::append_row(const IterationRecord& record) {
  progress_->append(format_progress_row(record, extra_));
}

void RunDirectory::append_event(const RunEvent& e) {
  events_->append("{\"iteration\": " + std::to_string(e.iteration) +
                  ", \"wall_s\": " + (std::isfinite(e.wall_s) ? format_real(e.wall_s) : "null") +
                  ", \"kind\": " + json_string(e.kind) + ", \"message\": " + json_string(e.message) + "}\n");
}

fs::path RunDirectory::save_checkpoint(const Checkpoint& c) {
  const fs::path p = checkpoint_path(path(), c.measured_iterations);
  check_subdirectory(p.parent_path());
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

void RunDirectory::reserve_space(std::size_t bytes) {
  const fs::path p = path() / reserve_name;
  // Through a link, the zeros would overwrite the file it points to: refused (InputError).
  const int fd = open_regular_file(p, O_WRONLY | O_CREAT | O_TRUNC, Links::refuse);
  if (fd < 0) return;
  const int rc = ::posix_fallocate(fd, 0, static_cast<off_t>(bytes));
  ::close(fd);
  reserved_ = true;
  if (rc != 0) release_space();
}

void RunDirectory::release_space() {
  if (!reserved_) return;
  reserved_ = false;
  ::unlink((path() / reserve_name).c_str());
}

}  // namespace pois
