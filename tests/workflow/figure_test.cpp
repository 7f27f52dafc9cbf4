// What figures and messages say (issue 27): a plot's caption names what each band's interval
// is over, a figure file's suffix is the format written, and counts agree with their number.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/count.hpp"
#include "workflow_support.hpp"

namespace {

using namespace workflow;

class Figure : public Workflow {
 protected:
  // A sweep of 2 seeds of 3 small iterations.
  Result run_sweep(const fs::path& out) {
    return run({"sweep", ppois_manifest, "--seeds", "2", "--jobs", "2", "--out", out.string(), "--set",
                "run.iterations=3"},
               small);
  }
};

// The text of every <text class="caption"> element, in order.
std::vector<std::string> captions(const std::string& svg) {
  std::vector<std::string> out;
  const std::string open = "<text class=\"caption\"";
  for (std::size_t at = svg.find(open); at != std::string::npos; at = svg.find(open, at + 1)) {
    const std::size_t begin = svg.find('>', at) + 1;
    out.push_back(svg.substr(begin, svg.find("</text>", begin) - begin));
  }
  return out;
}

// Item 8: one band is over a batch's episodes, another over a sweep's seeds; the figure says
// which is which.
TEST_F(Figure, PlotCaptionSaysWhatEachBandIsOver) {
  const fs::path single = small_run("p-pois", 3);
  const fs::path sweep = dir_ / "sweep";
  Result r = run_sweep(sweep);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const fs::path svg = dir_ / "figure.svg";
  r = run({"plot", single.string(), sweep.string(), "-o", svg.string(), "--no-png"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::map<std::string, int> classes;
  EXPECT_EQ(check_xml(slurp(svg), classes), "svg");
  EXPECT_EQ(classes["caption"], 2);
  EXPECT_EQ(captions(slurp(svg)),
            (std::vector<std::string>{
                "band of p-pois: 95% Student-t interval of the mean over each batch's 12 episodes",
                "band of sweep (2 seeds): 95% Student-t interval of the mean over 2 seeds"}));
  // One kind of band: one line, naming no series.
  r = run({"plot", sweep.string(), "-o", svg.string(), "--no-png"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(captions(slurp(svg)),
            (std::vector<std::string>{"band: 95% Student-t interval of the mean over 2 seeds"}));
}

// Item 2: -o names an SVG; a .png (or anything else) is refused naming the flag, and nothing
// is written (the PNG is written beside the SVG).
TEST_F(Figure, PlotRefusesAFigureNameOfAnotherFormat) {
  const fs::path single = small_run("p-pois", 2);
  for (const char* name : {"figure.png", "figure.pdf", "figure"}) {
    const Result r = run({"plot", single.string(), "-o", (dir_ / name).string()});
    EXPECT_EQ(r.code, 2) << name;
    EXPECT_NE(r.err.find("-o: " + (dir_ / name).string() + ": the figure is written as SVG"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir_ / name)) << name;
  }
}

// Item 10: "1 figure", never "1 figures" (::pois: workflow::pois is the executable).
TEST(Count, TheNounAgreesWithItsNumber) {
  EXPECT_EQ(::pois::count(1, "figure"), "1 figure");
  EXPECT_EQ(::pois::count(0, "figure"), "0 figures");
  EXPECT_EQ(::pois::count(std::size_t{2}, "figure"), "2 figures");
  EXPECT_EQ(::pois::count(-1, "step"), "-1 steps");
  EXPECT_EQ(::pois::count(1, "series", "series"), "1 series");
  EXPECT_EQ(::pois::count(3, "entry", "entries"), "3 entries");
  EXPECT_EQ(::pois::count(1, "entry", "entries"), "1 entry");
}

}  // namespace
