// The checkpoint format: bit-exact parameters, refusal of truncated, corrupted and
// foreign-version files, atomic replacement.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "checkpoint/atomic_file.hpp"
#include "checkpoint/checkpoint.hpp"
#include "core/errors.hpp"

namespace fs = std::filesystem;

namespace {

pois::Checkpoint sample_checkpoint() {
  pois::Checkpoint c;
  c.algorithm = "p-pois";
  c.behaviour = "parameter-based";
  c.manifest_fingerprint = 0x0123456789abcdefULL;
  c.iteration = 7;
  c.measured_iterations = 8;
  c.episodes = 700;
  c.timesteps = 123457;
  c.wall_s = 1.0 / 3.0;
  c.rng_seed = 42;
  c.parameters.resize(8);
  c.parameters << 0.1, 1.0 / 3.0, -0.0, std::numeric_limits<double>::denorm_min(), 1e308, -2.5e-300,
      std::nextafter(1.0, 2.0), -123456.789;
  return c;
}

std::string message_of(const std::string& text) {
  try {
    pois::parse_checkpoint(text, "test.ckpt");
  } catch (const pois::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Checkpoint, ParametersReadBackBitExactly) {
  const pois::Checkpoint c = sample_checkpoint();
  const pois::Checkpoint r = pois::parse_checkpoint(pois::format_checkpoint(c), "test.ckpt");
  ASSERT_EQ(r.parameters.size(), c.parameters.size());
  EXPECT_EQ(std::memcmp(r.parameters.data(), c.parameters.data(), sizeof(double) * 8), 0);
  EXPECT_TRUE(std::signbit(r.parameters[2]));
  EXPECT_EQ(std::memcmp(&r.wall_s, &c.wall_s, sizeof(double)), 0);
  EXPECT_EQ(r.algorithm, "p-pois");
  EXPECT_EQ(r.behaviour, "parameter-based");
  EXPECT_EQ(r.manifest_fingerprint, c.manifest_fingerprint);
  EXPECT_EQ(r.iteration, 7u);
  EXPECT_EQ(r.measured_iterations, 8u);
  EXPECT_EQ(r.episodes, 700u);
  EXPECT_EQ(r.timesteps, 123457u);
  EXPECT_EQ(r.rng_seed, 42u);
}

TEST(Checkpoint, EveryTruncationIsRefused) {
  const std::string text = pois::format_checkpoint(sample_checkpoint());
  for (std::size_t n = 0; n < text.size(); ++n) {
    const std::string m = message_of(text.substr(0, n));
    EXPECT_NE(m.find("not a usable checkpoint"), std::string::npos) << "prefix of " << n << " bytes: " << m;
  }
  EXPECT_EQ(message_of(text), "");
}

TEST(Checkpoint, AnyChangedByteIsRefused) {
  const std::string text = pois::format_checkpoint(sample_checkpoint());
  const std::size_t end_line = text.rfind("\nend ");
  for (std::size_t i = 16; i < end_line; i += 7) {
    std::string bad = text;
    bad[i] = bad[i] == '1' ? '2' : '1';
    EXPECT_NE(message_of(bad), "") << "byte " << i;
  }
  std::string flipped = text;
  flipped[text.find("0.1\n")] = '1';
  EXPECT_NE(message_of(flipped).find("checksum"), std::string::npos) << message_of(flipped);
}

TEST(Checkpoint, OtherFormatVersionIsRefusedByName) {
  std::string text = pois::format_checkpoint(sample_checkpoint());
  text.replace(0, std::string("pois-checkpoint 1").size(), "pois-checkpoint 2");
  const std::string m = message_of(text);
  EXPECT_NE(m.find("format version 2 is not supported"), std::string::npos) << m;
  EXPECT_NE(message_of("PK\x03\x04 a zip file").find("does not start"), std::string::npos);
}

TEST(Checkpoint, AtomicWriteReplacesWholeAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / ("pois-checkpoint-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path path = pois::checkpoint_path(dir, 8);
  pois::Checkpoint c = sample_checkpoint();
  pois::write_checkpoint(path, c);
  c.iteration = c.measured_iterations = 9;
  pois::write_checkpoint(pois::checkpoint_path(dir, 9), c);
  // A crash mid-write leaves only a temporary file, which is never read.
  std::ofstream(pois::checkpoint_path(dir, 10).string() + ".tmp") << "pois-checkpoint 1\nalgorithm p-";
  EXPECT_EQ(pois::latest_checkpoint(dir), pois::checkpoint_path(dir, 9));
  EXPECT_EQ(pois::read_checkpoint(pois::latest_checkpoint(dir)).iteration, 9u);
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  // A truncated checkpoint file (e.g. copied partially) is refused, not loaded.
  const std::string whole = pois::format_checkpoint(c);
  std::ofstream(pois::checkpoint_path(dir, 11), std::ios::binary) << whole.substr(0, whole.size() / 2);
  EXPECT_THROW(pois::read_checkpoint(pois::latest_checkpoint(dir)), pois::InputError);
  fs::remove_all(dir);
}
