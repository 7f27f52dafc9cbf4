// docs/components.md is generated from the components' declared parameters; this keeps
// it from drifting when a schema changes.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace {

std::string command_output(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  char buf[4096];
  while (pipe && std::fgets(buf, sizeof buf, pipe.get())) out += buf;
  return out;
}

}  // namespace

TEST(Docs, ComponentReferenceMatchesTheBuiltPlugins) {
  std::ifstream in(POIS_COMPONENT_REFERENCE);
  std::stringstream committed;
  committed << in.rdbuf();
  const std::string generated = command_output(std::string("'") + POIS_EXECUTABLE + "' plugins --markdown");
  ASSERT_FALSE(generated.empty());
  EXPECT_EQ(generated, committed.str()) << "docs/components.md is out of date: regenerate it with\n"
                                           "  build/bin/pois plugins --markdown > docs/components.md";
}
