// The run directory's parts on their own: the progress.csv column table (header, writer
// and reader agree) and the run lock (a second holder is refused, a stale pid reported).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "run/progress_table.hpp"
#include "run/run_lock.hpp"

namespace {

namespace fs = std::filesystem;

pois::IterationRecord sample_record() {
  pois::IterationRecord r;
  r.iteration = 7;
  r.episodes = 700;
  r.timesteps = 123456;
  r.return_mean = -12.5;
  r.return_std = 3.25;
  r.return_min = -std::numeric_limits<double>::infinity();
  r.return_max = 1e-300;
  r.wall_s = 4.5;
  r.report.bound = 0.125;
  r.report.divergence = std::numeric_limits<double>::infinity();
  r.report.offline_iterations = 12;
  r.report.evaluations = 40;
  r.report.rollbacks = 2;
  r.sample_s = 0.5;
  r.optimize_s = 0.25;
  return r;
}

TEST(ProgressTable, HeaderNamesEveryColumnOnceInOrder) {
  const auto& names = pois::progress_columns();
  ASSERT_EQ(names.size(), pois::progress_table().size());
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  std::string joined;
  for (const auto& n : names) joined += (joined.empty() ? "" : ",") + n;
  EXPECT_EQ(pois::progress_header(), joined);
  EXPECT_EQ(
      joined.rfind("iteration,episodes,timesteps,return_mean,return_std,return_min,return_max,wall_s,", 0),
      0u);
}

TEST(ProgressTable, RowsReadBackAsWritten) {
  const pois::IterationRecord r = sample_record();
  const std::string row = pois::format_progress_row(r);
  ASSERT_EQ(row.back(), '\n');
  pois::IterationRecord back;
  std::string why;
  ASSERT_TRUE(pois::parse_progress_row(row.substr(0, row.size() - 1), back, why)) << why;
  EXPECT_EQ(pois::format_progress_row(back), row);
  EXPECT_EQ(back.iteration, 7u);
  EXPECT_EQ(back.timesteps, 123456u);
  EXPECT_TRUE(std::isnan(back.report.estimate));  // never computed: an empty cell
  EXPECT_EQ(back.report.divergence, std::numeric_limits<double>::infinity());
  EXPECT_EQ(back.return_min, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(back.report.rollbacks, 2);
}

TEST(ProgressTable, RefusesWhatTheWriterNeverWrites) {
  std::string row = pois::format_progress_row(sample_record());
  row.pop_back();
  pois::IterationRecord r;
  std::string why;
  EXPECT_FALSE(pois::parse_progress_row("garbage,row,here", r, why));
  EXPECT_EQ(why, "iteration is not a count: \"garbage\"");
  EXPECT_FALSE(pois::parse_progress_row(row.substr(0, 30), r, why));
  EXPECT_NE(why.find("where the header has 20"), std::string::npos) << why;
  EXPECT_FALSE(pois::parse_progress_row(row + ",1", r, why));
  EXPECT_EQ(why, "21 cells where the header has 20");
  for (const std::string bad : {"nan", "1.5x", "-3", "infinity", " 1"}) {
    std::string changed = row;
    changed.replace(changed.find(',') + 1, changed.find(',', changed.find(',') + 1) - changed.find(',') - 1,
                    bad);
    EXPECT_FALSE(pois::parse_progress_row(changed, r, why)) << bad;
    EXPECT_EQ(why, "episodes is not a count: \"" + bad + "\"");
  }
  std::string real = row;
  real.replace(real.find(",-12.5,"), 7, ",nan,");
  EXPECT_FALSE(pois::parse_progress_row(real, r, why));
  EXPECT_EQ(why, "return_mean is not a number: \"nan\"");
}

class Lock : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pois-lock-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(Lock, ASecondHolderIsRefusedNamingTheFirst) {
  {
    pois::RunLock first = pois::RunLock::acquire(dir_ / "run", "run");
    EXPECT_EQ(first.stale_pid(), 0);
    EXPECT_EQ(slurp(dir_ / "run" / "pois.lock"), std::to_string(::getpid()) + " run\n");
    // flock belongs to an open file: a second open, even in this process, is refused.
    try {
      pois::RunLock second = pois::RunLock::acquire(dir_ / "run", "resume");
      ADD_FAILURE() << "a second lock was granted";
    } catch (const pois::InputError& e) {
      EXPECT_EQ(e.where().file, (dir_ / "run").string());
      EXPECT_EQ(e.message().rfind("in use by pois process " + std::to_string(::getpid()) + " (run)", 0), 0u)
          << e.what();
    }
    EXPECT_EQ(slurp(dir_ / "run" / "pois.lock"), std::to_string(::getpid()) + " run\n")
        << "a refused process must not touch the holder's file";
  }
  // Released: emptied, and free again.
  EXPECT_EQ(slurp(dir_ / "run" / "pois.lock"), "");
  pois::RunLock again = pois::RunLock::acquire(dir_ / "run", "resume");
  EXPECT_EQ(again.stale_pid(), 0);
}

TEST_F(Lock, APidLeftInTheFileIsReportedAsStale) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "pois.lock") << "424242 resume\n";
  pois::RunLock lock = pois::RunLock::acquire(dir_, "run");
  EXPECT_EQ(lock.stale_pid(), 424242);
  EXPECT_EQ(lock.stale_command(), "resume");
}

}  // namespace
