// Through the pois app: an MJCF file that does not load is a manifest error at the
// `model` key (file:line:col of its value) carrying MuJoCo's own message with its line,
// exit 2; a good file validates.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

namespace {

struct Result {
  int status;
  std::string output;
};

Result run(const std::string& cmd) {
  Result r{-1, {}};
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) r.output += buf;
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::filesystem::path write_case(const std::string& name, const std::string& xml) {
  const auto dir = std::filesystem::temp_directory_path() / ("pois_mujoco_" + name);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "robot.xml") << xml;
  std::ofstream(dir / "robot.toml")
      << "[run]\niterations = 1\nepisodes = 2\nhorizon = 5\n\n"
         "[algorithm]\nname = \"p-pois\"\n\n"
         "[environment]\nplugin = \"mujoco\"\ncomponent = \"model\"\n"
         "model = \"" +
             (dir / "robot.xml").string() +
             "\"\n\n"
             "[policy]\nplugin = \"gaussian\"\ncomponent = \"linear-controller\"\n\n"
             "[hyperpolicy]\nplugin = \"gaussian\"\ncomponent = \"diagonal-gaussian\"\n\n"
             "[step]\nplugin = \"linesearch\"\ncomponent = \"parabolic\"\n";
  return dir;
}

const char* good_robot =
    "<mujoco>\n  <worldbody>\n    <body name=\"arm\">\n      <joint name=\"j\" type=\"hinge\" axis=\"0 1 "
    "0\"/>\n"
    "      <geom type=\"capsule\" fromto=\"0 0 0 0 0 1\" size=\"0.05\"/>\n    </body>\n  </worldbody>\n"
    "  <actuator>\n    <motor joint=\"j\" ctrllimited=\"true\" ctrlrange=\"-2 2\"/>\n  "
    "</actuator>\n</mujoco>\n";

}  // namespace

TEST(MujocoManifest, BrokenModelFileIsAnErrorAtTheModelKey) {
  std::string xml = good_robot;
  xml.replace(xml.find("size="), 5, "wobble=\"1\" size=");
  const auto dir = write_case("broken", xml);
  const Result r = run("'" POIS_EXECUTABLE "' validate '" + (dir / "robot.toml").string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  // Line 12 of the manifest holds `model = ...`; its value starts at column 9.
  EXPECT_NE(r.output.find((dir / "robot.toml").string() + ":12:9: \"environment.model\""), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("wobble"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("line 5"), std::string::npos) << r.output;
  std::filesystem::remove_all(dir);
}

TEST(MujocoManifest, GoodModelFileValidates) {
  const auto dir = write_case("good", good_robot);
  const Result r = run("'" POIS_EXECUTABLE "' validate '" + (dir / "robot.toml").string() + "'");
  EXPECT_EQ(r.status, 0) << r.output;
  std::filesystem::remove_all(dir);
}
