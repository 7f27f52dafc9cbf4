// Plugin files that are not what they claim: damaged ELF headers, text, directories, FIFOs,
// devices, odd ABI tags. Each is refused with a message naming what is wrong; none crashes
// or blocks (the library calls run in a child process, so a crash fails the test).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "registry/plugin_library.hpp"
#include "registry/registry.hpp"

namespace fs = std::filesystem;
using namespace pois;
using pois::testing::run_in_child;

namespace {

const fs::path test_plugins = POIS_TEST_PLUGIN_DIR;
const fs::path shipped = POIS_SHIPPED_PLUGIN_FILE;

class PluginFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pois-plugin-file-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A copy of the shipped plugin with byte `offset` set to `value`.
  fs::path corrupted_copy(const std::string& name, std::size_t offset, unsigned char value) {
    std::ifstream in(shipped, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bytes.at(offset) = static_cast<char>(value);
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

  // The message of what `f` throws, or "(no error)"; run in a child.
  template <class F>
  pois::testing::ChildOutcome error_in_child(F f, unsigned seconds = 20) {
    return run_in_child(
        [f] {
          try {
            f();
          } catch (const std::exception& e) {
            return std::string(e.what());
          }
          return std::string("(no error)");
        },
        seconds);
  }

  // `pois ARGS` with stdout and stderr; code is -1 if it did not exit normally.
  struct Result {
    int code = -1;
    std::string out, err;
  };
  Result pois(const std::string& args) {
    const std::string cmd = std::string(POIS_EXECUTABLE) + " " + args + " >" + (dir_ / "out").string() +
                            " 2>" + (dir_ / "err").string();
    const int status = std::system(cmd.c_str());
    Result r;
    // sh reports a child's death by signal N as exit status 128 + N.
    r.code = WIFEXITED(status) && WEXITSTATUS(status) < 128 ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir_ / "out");
    r.err = slurp(dir_ / "err");
    return r;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  fs::path dir_;
};

// Issue 16, item 3: the low byte of e_shoff set to 0 made Boost.DLL's ELF reader crash.
TEST_F(PluginFile, ZeroedSectionHeaderOffsetIsRefusedNotACrash) {
  const fs::path broken = corrupted_copy("pois-broken.so", 40, 0);
  auto listed = error_in_child([broken] { PluginLibrary::list_without_loading(broken); });
  EXPECT_EQ(listed.signal, 0) << "listing crashed";
  EXPECT_NE(listed.output.find(broken.string() + ": unreadable: "), std::string::npos) << listed.output;
  auto loaded = error_in_child([broken] { PluginLibrary::load(broken); });
  EXPECT_EQ(loaded.signal, 0) << "loading crashed";
  EXPECT_NE(loaded.output.find("unreadable: "), std::string::npos) << loaded.output;
}

TEST_F(PluginFile, PluginsCommandListsABrokenFileAsUnreadableAndGoesOn) {
  corrupted_copy("pois-broken.so", 40, 0);
  fs::copy_file(test_plugins / "pois-testkit.so", dir_ / "pois-zzgood.so");  // listed after the broken one
  const Result r = pois("plugins --path " + dir_.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.out.find("plugin broken"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("unreadable: "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("plugin zzgood"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("walk"), std::string::npos) << r.out;
}

TEST_F(PluginFile, ManifestNamingABrokenFileIsRefused) {
  const fs::path broken = corrupted_copy("pois-broken.so", 40, 0);
  std::ifstream in(fs::path(POIS_MANIFEST_DIR) / "lqg-ppois.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string step = "[step]\nplugin = \"linesearch\"";
  ASSERT_NE(text.find(step), std::string::npos);
  text.replace(text.find(step), step.size(), "[step]\nplugin = \"" + broken.string() + "\"");
  std::ofstream(dir_ / "m.toml") << text;
  const Result r = pois("validate " + (dir_ / "m.toml").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("m.toml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unreadable: "), std::string::npos) << r.err;
}

// Without a full symbol table the components are read from the dynamic one.
TEST_F(PluginFile, AStrippedPluginIsListedAndLoaded) {
  const fs::path stripped = dir_ / "pois-stripped.so";
  ASSERT_EQ(
      std::system((std::string(POIS_STRIP) + " -o " + stripped.string() + " " + shipped.string()).c_str()),
      0);
  auto r = run_in_child([stripped] {
    const auto listed = PluginLibrary::list_without_loading(stripped);
    return std::to_string(listed.size()) + " listed, " +
           std::to_string(PluginLibrary::load(stripped)->components().size()) + " loaded";
  });
  const auto expected = std::to_string(PluginLibrary::list_without_loading(shipped).size());
  EXPECT_EQ(r.output, expected + " listed, " + expected + " loaded");
}

// Issue 16, item 8.
TEST_F(PluginFile, ATextFileIsNotAnElfSharedLibrary) {
  const fs::path text = dir_ / "pois-text.so";
  std::ofstream(text) << "this is not a library\n";
  auto r = error_in_child([text] { PluginLibrary::load(text); });
  EXPECT_EQ(r.signal, 0);
  EXPECT_NE(r.output.find("not an ELF shared library"), std::string::npos) << r.output;
  std::ofstream(dir_ / "pois-empty.so").flush();
  auto empty = error_in_child([this] { PluginLibrary::list_without_loading(dir_ / "pois-empty.so"); });
  EXPECT_NE(empty.output.find("not an ELF shared library"), std::string::npos) << empty.output;
}

TEST_F(PluginFile, DirectoriesFifosAndDevicesAreNamedForWhatTheyAre) {
  fs::create_directory(dir_ / "pois-dir.so");
  ASSERT_EQ(::mkfifo((dir_ / "pois-fifo.so").c_str(), 0600), 0);
  const std::vector<std::pair<fs::path, std::string>> cases = {{dir_ / "pois-dir.so", "is a directory"},
                                                               {dir_ / "pois-fifo.so", "is a FIFO"},
                                                               {"/dev/zero", "is a character device"},
                                                               {dir_ / "pois-absent.so", "does not exist"}};
  for (const auto& [path, expected] : cases) {
    // Both ways a file reaches the loader: a manifest's path, and the library itself.
    auto located = error_in_child([path = path] { Registry().locate(path.string()); }, 5);
    EXPECT_EQ(located.signal, 0) << path << " crashed or blocked";
    EXPECT_NE(located.output.find(expected), std::string::npos) << located.output;
    for (bool listing : {false, true}) {
      auto r = error_in_child(
          [path = path, listing] {
            if (listing)
              PluginLibrary::list_without_loading(path);
            else
              PluginLibrary::load(path);
          },
          5);
      EXPECT_EQ(r.signal, 0) << path << " crashed or blocked";
      EXPECT_NE(r.output.find(path.string() + ": " + expected), std::string::npos) << r.output;
    }
  }
}

TEST_F(PluginFile, AbiMismatchNamesWhatDiffers) {
  auto empty = error_in_child([] { PluginLibrary::load(test_plugins / "pois-emptyabi.so"); });
  EXPECT_NE(empty.output.find("ABI mismatch"), std::string::npos) << empty.output;
  EXPECT_NE(empty.output.find("the plugin has no ABI tag"), std::string::npos) << empty.output;
  auto malformed = error_in_child([] { PluginLibrary::load(test_plugins / "pois-malformedabi.so"); });
  EXPECT_NE(malformed.output.find("ABI mismatch"), std::string::npos) << malformed.output;
  EXPECT_NE(malformed.output.find("\"not-a-tag\""), std::string::npos) << malformed.output;
  for (const auto* r : {&empty, &malformed})
    EXPECT_EQ(r->output.find("(none)"), std::string::npos) << r->output;
}

}  // namespace
