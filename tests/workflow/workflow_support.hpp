// What the workflow tests share: driving `pois` as a child process, reading its files,
// and a fixture with a scratch directory per test.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace workflow {

namespace fs = std::filesystem;

inline const std::string pois = POIS_EXECUTABLE;
inline const std::string ppois_manifest = std::string(POIS_MANIFEST_DIR) + "/cartpole-classic-ppois.toml";
inline const std::string apois_manifest = std::string(POIS_WORKFLOW_DIR) + "/cartpole-classic-apois.toml";
// Small and fast: the analytic cart-pole, few short episodes, one thread.
inline const std::vector<std::string> small = {"--set", "run.episodes=12", "--set", "run.horizon=60",
                                               "--set", "run.threads=1",   "--set", "run.checkpoint_every=2"};

struct Result {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

inline std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> v;
  std::string c;
  std::istringstream in(line);
  while (std::getline(in, c, ',')) v.push_back(c);
  if (!line.empty() && line.back() == ',') v.push_back("");
  return v;
}

// progress.csv without the timing columns, which differ between any two runs.
inline std::string progress_without_timing(const fs::path& run) {
  const auto rows = lines(slurp(run / "progress.csv"));
  if (rows.empty()) return "";
  const auto header = cells(rows[0]);
  std::string out;
  for (const auto& r : rows) {
    const auto c = cells(r);
    for (std::size_t i = 0; i < c.size(); ++i)
      if (header[i] != "wall_s" && header[i] != "sample_s" && header[i] != "optimize_s") out += c[i] + ",";
    out += "\n";
  }
  return out;
}

inline pid_t spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// Like spawn, in a child with one resource limit set (and SIGXFSZ ignored, so a file past
// RLIMIT_FSIZE fails to write rather than killing the child).
inline pid_t spawn_limited(const std::vector<std::string>& args, const fs::path& out, const fs::path& err,
                           int resource, rlim_t limit) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(126);
    const rlimit l{limit, limit};
    if (::setrlimit(resource, &l) != 0) ::_exit(126);
    ::signal(SIGXFSZ, SIG_IGN);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  EXPECT_GT(pid, 0);
  return pid;
}

// The exit code of a child (128 + signal when a signal ended it).
inline int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Polls `done` every 20 ms for up to `seconds`; returns whether it came true.
template <typename Done>
bool wait_until(Done done, double seconds = 60) {
  for (int i = 0; i < static_cast<int>(seconds * 50); ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

inline std::size_t rows(const fs::path& run) {
  const auto l = lines(slurp(run / "progress.csv"));
  return l.empty() ? 0 : l.size() - 1;
}

// Well-formed XML: every tag closed in order, attributes quoted; returns the root's name.
inline std::string check_xml(const std::string& text, std::map<std::string, int>& classes) {
  std::vector<std::string> stack;
  std::string root;
  std::size_t i = 0;
  while ((i = text.find('<', i)) != std::string::npos) {
    const std::size_t j = text.find('>', i);
    if (j == std::string::npos) return "unterminated tag";
    const std::string tag = text.substr(i + 1, j - i - 1);
    i = j + 1;
    if (tag.rfind("?xml", 0) == 0) continue;
    if (tag.front() == '/') {
      if (stack.empty() || stack.back() != tag.substr(1)) return "mismatched </" + tag.substr(1) + ">";
      stack.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" /"));
    std::size_t quotes = 0;
    for (char c : tag) quotes += c == '"';
    if (quotes % 2) return "unbalanced quotes in <" + name + ">";
    const auto cls = tag.find("class=\"");
    if (cls != std::string::npos) ++classes[tag.substr(cls + 7, tag.find('"', cls + 7) - cls - 7)];
    if (root.empty()) root = name;
    if (tag.back() != '/') stack.push_back(name);
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  return root;
}

class Workflow : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pois-workflow-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result run(std::vector<std::string> args, const std::vector<std::string>& extra = {}) {
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.begin(), pois);
    const pid_t pid = spawn(args, dir_ / "stdout", dir_ / "stderr");
    int status = 0;
    ::waitpid(pid, &status, 0);
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir_ / "stdout");
    r.err = slurp(dir_ / "stderr");
    return r;
  }
  // A complete small P-POIS run of `iterations` iterations in dir_/name.
  fs::path small_run(const std::string& name, int iterations, const std::string& manifest = ppois_manifest) {
    const fs::path d = dir_ / name;
    Result r = run({"run", manifest, "--out", d.string(), "--quiet", "--set",
                    "run.iterations=" + std::to_string(iterations)},
                   small);
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    return d;
  }

  fs::path dir_;
};

}  // namespace workflow
