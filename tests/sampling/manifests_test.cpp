// Every manifest shipped in apps/manifests (recursively) is valid: it parses, resolves
// against the built plugins and builds its Experiment, as `pois validate` does, and opens
// with a comment saying what it runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "manifest_run.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> shipped_manifests() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(POIS_MANIFEST_DIR))
    if (e.is_regular_file() && e.path().extension() == ".toml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ShippedManifests, EveryManifestBuildsItsExperiment) {
  const auto manifests = shipped_manifests();
  // The embedded default and the ones this suite's learning tests drive, at least.
  ASSERT_GE(manifests.size(), 5u);
  for (const auto& path : manifests) {
    SCOPED_TRACE(path.string());
    try {
      auto built = pois::testing::build_manifest(path);
      EXPECT_FALSE(built->experiment->description().empty());
    } catch (const std::exception& e) {
      ADD_FAILURE() << path << " does not validate: " << e.what();
    }
  }
}

TEST(ShippedManifests, EveryManifestOpensWithAComment) {
  for (const auto& path : shipped_manifests()) {
    std::ifstream in(path);
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first.rfind("# ", 0), 0u) << path << " should start with a comment saying what it runs";
  }
}

}  // namespace
