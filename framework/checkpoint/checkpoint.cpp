#include "checkpoint/checkpoint.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "checkpoint/atomic_file.hpp"
#include "core/errors.hpp"
#include "core/regular_file.hpp"

namespace pois {

namespace fs = std::filesystem;

namespace {

constexpr const char* magic = "pois-checkpoint";

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

class Reader {
 public:
  Reader(const std::string& body, std::string origin) : in_(body), origin_(std::move(origin)) {}

  [[noreturn]] void refuse(const std::string& why) const {
    throw InputError({origin_, 0, 0}, "not a usable checkpoint: " + why);
  }
  // The value of the next line, which must be "key value".
  std::string value(const std::string& key) {
    std::string line;
    while (std::getline(in_, line))
      if (!line.empty() && line[0] != '#') {
        const auto space = line.find(' ');
        if (line.substr(0, space) != key) refuse("expected \"" + key + "\", found \"" + line + "\"");
        return space == std::string::npos ? "" : line.substr(space + 1);
      }
    refuse("missing \"" + key + "\"");
  }
  std::uint64_t unsigned_value(const std::string& key, int base = 10) {
    const std::string v = value(key);
    std::uint64_t x = 0;
    const auto r = std::from_chars(v.data(), v.data() + v.size(), x, base);
    if (r.ec != std::errc() || r.ptr != v.data() + v.size())
      refuse("bad value of " + key + ": \"" + v + "\"");
    return x;
  }
  double real(const std::string& v, const std::string& what) {
    double x = 0;
    const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
    if (r.ec != std::errc() || r.ptr != v.data() + v.size())
      refuse("bad number for " + what + ": \"" + v + "\"");
    return x;
  }
  std::string line(const std::string& what) {
    std::string l;
    if (!std::getline(in_, l)) refuse("missing " + what);
    return l;
  }
  bool at_end() {
    std::string rest;
    while (std::getline(in_, rest))
      if (!rest.empty()) return false;
    return true;
  }

 private:
  std::istringstream in_;
  std::string origin_;
};

}  // namespace

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string format_checkpoint(const Checkpoint& c) {
  std::ostringstream os;
  os << magic << ' ' << Checkpoint::format_version << "\n"
     << "# pois run checkpoint; see docs/workflow.md. Do not edit: the end line checks every byte.\n"
     << "algorithm " << c.algorithm << "\n"
     << "behaviour " << c.behaviour << "\n"
     << "manifest_fingerprint " << hex64(c.manifest_fingerprint) << "\n"
     << "iteration " << c.iteration << "\n"
     << "measured_iterations " << c.measured_iterations << "\n"
     << "episodes " << c.episodes << "\n"
     << "timesteps " << c.timesteps << "\n"
     << "wall_s " << shortest(c.wall_s) << "\n"
     << "rng_seed " << c.rng_seed << "\n"
     << "rng_next_iteration " << c.iteration << "\n"
     << "optimizer_state ";
  if (c.algorithm_state.size() == 0)
    os << "none\n";
  else
    os << c.algorithm_state.size() << "\n";
  for (Eigen::Index i = 0; i < c.algorithm_state.size(); ++i) os << shortest(c.algorithm_state[i]) << "\n";
  os << "parameters " << c.parameters.size() << "\n";
  for (Eigen::Index i = 0; i < c.parameters.size(); ++i) os << shortest(c.parameters[i]) << "\n";
  const std::string body = os.str();
  return body + "end " + std::to_string(body.size()) + " " + hex64(fnv1a64(body)) + "\n";
}

Checkpoint parse_checkpoint(const std::string& text, const std::string& origin) {
  Reader whole(text, origin);
  if (text.rfind(std::string(magic) + " ", 0) != 0)
    whole.refuse("it does not start with \"pois-checkpoint\"");
  {
    // The version decides how to read the rest, so it is checked before the end line.
    const auto eol = text.find('\n');
    const std::string version =
        text.substr(std::string(magic).size() + 1, eol - std::string(magic).size() - 1);
    if (version != std::to_string(Checkpoint::format_version))
      whole.refuse("format version " + version + " is not supported (this pois reads version " +
                   std::to_string(Checkpoint::format_version) + ")");
  }
  // The end line: "end <bytes> <checksum>" right after exactly <bytes> bytes.
  const auto end_at = text.rfind("\nend ");
  if (end_at == std::string::npos || text.empty() || text.back() != '\n')
    whole.refuse("it is truncated (no end line)");
  const std::string body = text.substr(0, end_at + 1);
  std::istringstream end_line(text.substr(end_at + 5));
  std::size_t bytes = 0;
  std::string checksum;
  if (!(end_line >> bytes >> checksum) || bytes != body.size())
    whole.refuse("its length does not match the end line (truncated or edited)");
  if (checksum != hex64(fnv1a64(body))) whole.refuse("its checksum does not match (corrupted or edited)");

  Reader r(body, origin);
  r.value(magic);
  Checkpoint c;
  c.algorithm = r.value("algorithm");
  c.behaviour = r.value("behaviour");
  if (c.behaviour != "parameter-based" && c.behaviour != "action-based")
    r.refuse("unknown behaviour " + c.behaviour);
  c.manifest_fingerprint = r.unsigned_value("manifest_fingerprint", 16);
  c.iteration = r.unsigned_value("iteration");
  c.measured_iterations = r.unsigned_value("measured_iterations");
  c.episodes = r.unsigned_value("episodes");
  c.timesteps = r.unsigned_value("timesteps");
  c.wall_s = r.real(r.value("wall_s"), "wall_s");
  c.rng_seed = r.unsigned_value("rng_seed");
  if (r.unsigned_value("rng_next_iteration") != c.iteration)
    r.refuse("rng_next_iteration differs from iteration");
  const std::string state = r.value("optimizer_state");
  if (state != "none") {
    std::uint64_t m = 0;
    const auto [end, ec] = std::from_chars(state.data(), state.data() + state.size(), m);
    if (ec != std::errc() || end != state.data() + state.size() || m == 0 || m > (1u << 24))
      r.refuse("unknown optimizer state \"" + state + "\"");
    c.algorithm_state.resize(static_cast<Eigen::Index>(m));
    for (Eigen::Index i = 0; i < c.algorithm_state.size(); ++i)
      c.algorithm_state[i] =
          r.real(r.line("optimizer state " + std::to_string(i)), "optimizer state " + std::to_string(i));
  }
  const std::uint64_t n = r.unsigned_value("parameters");
  if (n > (1u << 24)) r.refuse("implausible parameter count");
  c.parameters.resize(static_cast<Eigen::Index>(n));
  for (Eigen::Index i = 0; i < c.parameters.size(); ++i) {
    c.parameters[i] = r.real(r.line("parameter " + std::to_string(i)), "parameter " + std::to_string(i));
    // A run writes finite parameters only (a non-finite batch fails it): a checksum over a
    // nan or inf was made by hand, and training on from it would learn nothing.
    if (!std::isfinite(c.parameters[i]))
      r.refuse("parameter " + std::to_string(i) + " is " + shortest(c.parameters[i]) +
               "; a run's parameters are finite");
  }
  if (!r.at_end()) r.refuse("unexpected lines after the parameters");
  if (c.measured_iterations < c.iteration || c.measured_iterations > c.iteration + 1)
    r.refuse("measured_iterations must be iteration or iteration + 1");
  return c;
}

void write_checkpoint(const fs::path& path, const Checkpoint& c) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  write_file_atomically(path, format_checkpoint(c));
}

Checkpoint read_checkpoint(const fs::path& path) {
  // Never blocks: a FIFO or device is refused before it is opened (core/regular_file.hpp).
  return parse_checkpoint(read_regular_file(path, Links::follow), path.string());
}

fs::path checkpoint_path(const fs::path& run_directory, std::size_t iteration) {
  char name[48];
  std::snprintf(name, sizeof name, "iteration-%06zu.ckpt", iteration);
  return run_directory / "checkpoints" / name;
}

std::vector<fs::path> checkpoints(const fs::path& run_directory) {
  std::error_code ec;
  std::vector<std::pair<std::size_t, fs::path>> found;
  for (const auto& entry : fs::directory_iterator(run_directory / "checkpoints", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("iteration-", 0) != 0 || entry.path().extension() != ".ckpt") continue;
    std::size_t k = 0;
    const char* first = name.data() + 10;
    const auto r = std::from_chars(first, name.data() + name.size() - 5, k);
    if (r.ec != std::errc()) continue;
    found.emplace_back(k, entry.path());
  }
  std::sort(found.begin(), found.end());
  std::vector<fs::path> paths;
  for (auto& f : found) paths.push_back(std::move(f.second));
  return paths;
}

fs::path latest_checkpoint(const fs::path& run_directory) {
  const auto all = checkpoints(run_directory);
  return all.empty() ? fs::path() : all.back();
}

}  // namespace pois
