// Every relative link and image of README.md and docs/*.md names a file of the tree, so
// renaming a figure or a page cannot leave a dangling reference behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> pages() {
  const fs::path root(POIS_SOURCE_DIR);
  std::vector<fs::path> out{root / "README.md"};
  for (const auto& e : fs::directory_iterator(root / "docs"))
    if (e.path().extension() == ".md") out.push_back(e.path());
  return out;
}

}  // namespace

TEST(Docs, EveryRelativeLinkNamesAFileOfTheTree) {
  // [text](target) and ![alt](target); the target up to a space (a title) or '#'.
  const std::regex link(R"(\]\(([^)\s#]+)(#[^)\s]*)?(\s+"[^"]*")?\))");
  std::size_t checked = 0;
  for (const fs::path& page : pages()) {
    std::ifstream in(page);
    ASSERT_TRUE(in) << page;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      for (std::sregex_iterator m(line.begin(), line.end(), link), end; m != end; ++m) {
        const std::string target = (*m)[1];
        if (target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0) continue;
        ++checked;
        EXPECT_TRUE(fs::exists(page.parent_path() / target))
            << page.filename().string() << ":" << number << ": no file " << target;
      }
    }
  }
  EXPECT_GT(checked, 20u);  // the pages do link to each other and to their figures
}
