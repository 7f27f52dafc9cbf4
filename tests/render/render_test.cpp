// `pois eval RUN --render FILE.svg [--episode K]`.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <regex>

#include "workflow_support.hpp"

namespace workflow {
namespace {

const std::string manifests = POIS_MANIFEST_DIR;

// A small XML well-formedness check: one root, tags nested and closed in order,
// attributes quoted and unique, only the five predefined entities and character
// references, no '<' in attribute values or text. Returns "" or the first problem.
std::string xml_problem(const std::string& x) {
  std::vector<std::string> open;
  std::size_t i = 0, roots = 0;
  const auto name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':' || c == '.';
  };
  const auto entity_ok = [&](std::size_t at) {  // x[at] == '&'
    static const std::regex entity("&(lt|gt|amp|quot|apos|#[0-9]+|#x[0-9a-fA-F]+);");
    return std::regex_search(x.begin() + static_cast<long>(at),
                             x.begin() + static_cast<long>(std::min(x.size(), at + 12)), entity,
                             std::regex_constants::match_continuous);
  };
  const auto where = [&](std::size_t at) { return " at offset " + std::to_string(at); };
  if (x.rfind("<?xml", 0) == 0) i = x.find("?>") + 2;
  while (i < x.size()) {
    if (x[i] != '<') {
      if (x[i] == '&' && !entity_ok(i)) return "bad entity" + where(i);
      if (open.empty() && !std::isspace(static_cast<unsigned char>(x[i])))
        return "text outside the root" + where(i);
      ++i;
      continue;
    }
    if (x.compare(i, 4, "<!--") == 0) {
      const std::size_t end = x.find("-->", i);
      if (end == std::string::npos) return "unclosed comment" + where(i);
      i = end + 3;
      continue;
    }
    const bool closing = i + 1 < x.size() && x[i + 1] == '/';
    std::size_t j = i + (closing ? 2 : 1);
    const std::size_t name_start = j;
    while (j < x.size() && name_char(x[j])) ++j;
    const std::string name = x.substr(name_start, j - name_start);
    if (name.empty()) return "tag without a name" + where(i);
    if (closing) {
      while (j < x.size() && std::isspace(static_cast<unsigned char>(x[j]))) ++j;
      if (j >= x.size() || x[j] != '>') return "bad end tag" + where(i);
      if (open.empty() || open.back() != name)
        return "</" + name + "> does not close <" + (open.empty() ? "" : open.back()) + ">" + where(i);
      open.pop_back();
      i = j + 1;
      continue;
    }
    std::vector<std::string> attributes;
    for (;;) {
      while (j < x.size() && std::isspace(static_cast<unsigned char>(x[j]))) ++j;
      if (j >= x.size()) return "unclosed tag <" + name + ">" + where(i);
      if (x[j] == '>' || x.compare(j, 2, "/>") == 0) break;
      const std::size_t a = j;
      while (j < x.size() && name_char(x[j])) ++j;
      const std::string attribute = x.substr(a, j - a);
      if (attribute.empty() || j + 1 >= x.size() || x[j] != '=' || (x[j + 1] != '"' && x[j + 1] != '\''))
        return "bad attribute in <" + name + ">" + where(a);
      if (std::find(attributes.begin(), attributes.end(), attribute) != attributes.end())
        return "repeated attribute " + attribute + where(a);
      attributes.push_back(attribute);
      const char quote = x[j + 1];
      const std::size_t end = x.find(quote, j + 2);
      if (end == std::string::npos) return "unclosed attribute value" + where(a);
      for (std::size_t k = j + 2; k < end; ++k) {
        if (x[k] == '<') return "'<' in an attribute value" + where(k);
        if (x[k] == '&' && !entity_ok(k)) return "bad entity" + where(k);
      }
      j = end + 1;
    }
    const bool empty = x[j] == '/';
    if (open.empty() && ++roots > 1) return "a second root element" + where(i);
    if (!empty) open.push_back(name);
    i = j + (empty ? 2 : 1);
  }
  if (!open.empty()) return "<" + open.back() + "> is never closed";
  if (roots != 1) return "no root element";
  return "";
}

double attribute_number(const std::string& tag, const std::string& name) {
  const std::regex r(name + "=\"([-0-9.e]+)s?\"");
  std::smatch m;
  return std::regex_search(tag, m, r) ? std::stod(m[1]) : std::nan("");
}

std::string attribute(const std::string& tag, const std::string& name) {
  const std::regex r(" " + name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(tag, m, r) ? std::string(m[1]) : std::string();
}

std::vector<double> numbers(const std::string& list) {
  std::vector<double> v;
  std::istringstream in(list);
  for (std::string item; std::getline(in, item, ';');) v.push_back(std::stod(item));
  return v;
}

struct Frame {
  std::size_t step = 0;
  std::vector<std::string> values;
  std::vector<double> key_times;
  double duration = 0;
  std::string body;
};

std::vector<Frame> frames(const std::string& svg) {
  std::vector<Frame> out;
  const std::string open = "<g class=\"frame\" data-step=\"";
  for (std::size_t at = svg.find(open); at != std::string::npos; at = svg.find(open, at + 1)) {
    Frame f;
    f.step = std::stoul(svg.substr(at + open.size()));
    const std::size_t begin = svg.find('>', at) + 1, end = svg.find("</g>\n", begin);
    f.body = svg.substr(begin, end - begin);
    const std::size_t a = f.body.find("<animate attributeName=\"visibility\"");
    if (a != std::string::npos) {
      const std::string tag = f.body.substr(a, f.body.find("/>", a) - a);
      std::istringstream in(attribute(tag, "values"));
      for (std::string v; std::getline(in, v, ';');) f.values.push_back(v);
      f.key_times = numbers(attribute(tag, "keyTimes"));
      f.duration = attribute_number(tag, "dur");
      EXPECT_EQ(attribute(tag, "calcMode"), "discrete");
    }
    out.push_back(std::move(f));
  }
  return out;
}

// Every frame is visible exactly from its start to the next frame's start.
void expect_consistent_frames(const std::vector<Frame>& f, std::size_t recorded_steps) {
  ASSERT_GE(f.size(), 2u);
  EXPECT_EQ(f.front().step, 0u);
  EXPECT_EQ(f.back().step, recorded_steps - 1);
  std::vector<double> starts, ends;
  for (std::size_t j = 0; j < f.size(); ++j) {
    SCOPED_TRACE("frame " + std::to_string(j));
    if (j > 0) {
      EXPECT_GT(f[j].step, f[j - 1].step);
    }
    EXPECT_EQ(f[j].duration, f[0].duration);
    ASSERT_EQ(f[j].values.size(), f[j].key_times.size());
    ASSERT_FALSE(f[j].key_times.empty());
    EXPECT_EQ(f[j].key_times.front(), 0.0);
    for (std::size_t k = 1; k < f[j].key_times.size(); ++k)
      EXPECT_GT(f[j].key_times[k], f[j].key_times[k - 1]);
    EXPECT_LE(f[j].key_times.back(), 1.0);
    const auto& v = f[j].values;
    const std::vector<std::string> expected = j == 0 ? std::vector<std::string>{"visible", "hidden"}
                                              : j + 1 == f.size()
                                                  ? std::vector<std::string>{"hidden", "visible"}
                                                  : std::vector<std::string>{"hidden", "visible", "hidden"};
    EXPECT_EQ(v, expected);
    starts.push_back(j == 0 ? 0.0 : f[j].key_times[1]);
    ends.push_back(j + 1 == f.size() ? 1.0 : f[j].key_times.back());
  }
  for (std::size_t j = 0; j + 1 < f.size(); ++j) EXPECT_EQ(ends[j], starts[j + 1]) << "frame " << j;
  // Steps play at a constant rate: a frame's start is proportional to its step.
  // (keyTimes have 6 decimals.)
  const double per_step = starts.back() / static_cast<double>(f.back().step);
  for (std::size_t j = 1; j < f.size(); ++j)
    EXPECT_NEAR(starts[j], per_step * static_cast<double>(f[j].step), 1e-6) << "frame " << j;
}

// Steps of episode `episode` in an eval trace (rows "episode,t,...").
std::size_t trace_steps(const std::string& trace, std::size_t episode) {
  std::size_t n = 0;
  for (const auto& l : lines(trace))
    if (l.rfind(std::to_string(episode) + ",", 0) == 0) ++n;
  return n;
}

class Render : public Workflow {
 protected:
  // A short run of `manifest`; `--render` of episode `episode` of 3; the SVG's text.
  std::string render(const std::string& manifest, const std::vector<std::string>& settings,
                     std::size_t episode, std::size_t* steps = nullptr, std::string* output = nullptr) {
    const fs::path d = dir_ / "run";
    std::vector<std::string> args = {"run",          manifest,           "--out", d.string(),       "--quiet",
                                     "--set",        "run.iterations=2", "--set", "run.episodes=4", "--set",
                                     "run.threads=1"};
    for (const auto& s : settings) args.insert(args.end(), {"--set", s});
    Result r = run(args);
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    const fs::path svg = dir_ / "episode.svg", trace = dir_ / "trace.csv";
    r = run({"eval", d.string(), "--episodes", "3", "--render", svg.string(), "--episode",
             std::to_string(episode), "--trace", trace.string()});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    if (output) *output = r.out;
    if (steps) *steps = trace_steps(slurp(trace), episode);
    const std::string text = slurp(svg);
    EXPECT_EQ(xml_problem(text), "");
    return text;
  }
  // The testkit's walk (no render hook), never ending before the horizon.
  std::string walk_manifest(int horizon) {
    const fs::path manifest = dir_ / "walk.toml";
    std::ofstream(manifest) << "[plugins]\npaths = [\"" << POIS_TEST_PLUGIN_DIR << "\"]\n"
                            << "[run]\nhorizon = " << horizon << "\n[algorithm]\nname = \"p-pois\"\n"
                            << "[environment]\nplugin = \"testkit\"\ncomponent = \"walk\"\nlimit = 1e6\n"
                            << "[policy]\nplugin = \"gaussian\"\ncomponent = \"linear-controller\"\n";
    return manifest.string();
  }
};

TEST(XmlCheck, RefusesWhatIsNotWellFormed) {
  EXPECT_EQ(xml_problem("<svg a=\"1\"><g/><text>a &amp; b</text></svg>"), "");
  EXPECT_NE(xml_problem("<svg><g></svg>"), "");
  EXPECT_NE(xml_problem("<svg a=1/>"), "");
  EXPECT_NE(xml_problem("<svg a=\"1\" a=\"2\"/>"), "");
  EXPECT_NE(xml_problem("<svg>a & b</svg>"), "");
  EXPECT_NE(xml_problem("<svg/><svg/>"), "");
  EXPECT_NE(xml_problem("<svg><g>"), "");
}

TEST_F(Render, AnalyticCartPoleDrawsItselfFrameByFrame) {
  std::size_t steps = 0;
  std::string out;
  const std::string svg =
      render(manifests + "/cartpole-classic-ppois.toml", {"run.horizon=80"}, 1, &steps, &out);
  EXPECT_NE(out.find("the task's drawing"), std::string::npos) << out;
  ASSERT_GT(steps, 0u);
  const auto f = frames(svg);
  ASSERT_EQ(f.size(), steps + 1);  // after reset and after every step
  expect_consistent_frames(f, steps + 1);
  // dt 0.02 s: the episode plays in real time, then pauses for a second.
  EXPECT_NEAR(f[0].duration, 0.02 * static_cast<double>(steps + 1) + 1.0, 1e-6);
  // The cart (a polygon) and the pole (a bar) in every frame, the pole moving.
  for (const auto& frame : f) EXPECT_NE(frame.body.find("<polygon"), std::string::npos);
  EXPECT_NE(f.front().body, f.back().body);
  // Rendering changes no number eval prints.
  const Result plain = run({"eval", (dir_ / "run").string(), "--episodes", "3"});
  EXPECT_EQ(lines(plain.out).at(2), lines(out).at(2));  // the mean return
}

TEST_F(Render, Box2dCartPoleDrawsItsWorld) {
  std::size_t steps = 0;
  const std::string svg = render(manifests + "/paper/cartpole-ppois.toml", {"run.horizon=40"}, 0, &steps);
  const auto f = frames(svg);
  ASSERT_EQ(f.size(), steps + 1);
  expect_consistent_frames(f, steps + 1);
  // The track, the cart and the pole are polygons of the world; the hinge a ring.
  EXPECT_GE(std::count(f[0].body.begin(), f[0].body.end(), '\n'), 4);
  EXPECT_NE(f[0].body.find("fill=\"#ffffff\""), std::string::npos);
  EXPECT_NE(svg.find("x = 2.4"), std::string::npos);
}

TEST_F(Render, MujocoGeomsAreProjected) {
  std::size_t steps = 0;
  const std::string svg =
      render(manifests + "/paper/mujoco-double-inverted-pendulum-ppois.toml", {"run.horizon=30"}, 2, &steps);
  const auto f = frames(svg);
  ASSERT_EQ(f.size(), steps + 1);
  expect_consistent_frames(f, steps + 1);
  EXPECT_NE(f[0].body.find("stroke-linecap=\"round\""), std::string::npos);  // capsules
}

TEST_F(Render, LongEpisodesAreSubsampled) {
  std::size_t steps = 0;
  const std::string svg = render(walk_manifest(1200), {}, 0, &steps);
  ASSERT_EQ(steps, 1200u);
  const auto f = frames(svg);
  EXPECT_LE(f.size(), 500u);
  EXPECT_GE(f.size(), 250u);
  expect_consistent_frames(f, steps + 1);
}

TEST_F(Render, TaskWithoutTheHookIsPlottedAgainstTime) {
  std::size_t steps = 0;
  std::string out;
  const std::string svg = render(walk_manifest(25), {}, 0, &steps, &out);
  EXPECT_NE(out.find("observations against time"), std::string::npos) << out;
  EXPECT_EQ(steps, 25u);
  const auto f = frames(svg);
  ASSERT_EQ(f.size(), 26u);
  expect_consistent_frames(f, 26);
  EXPECT_NE(svg.find("observation 0"), std::string::npos);
  // 1/30 s per step when the task does not say.
  EXPECT_NEAR(f[0].duration, 26.0 / 30.0 + 1.0, 1e-6);
}

TEST_F(Render, BadFlagsAreRefusedByName) {
  const fs::path d = small_run("run", 2);
  Result r = run({"eval", d.string(), "--episode", "0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--episode"), std::string::npos) << r.err;
  r = run({"eval", d.string(), "--episodes", "3", "--render", (dir_ / "a.svg").string(), "--episode", "3"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--episode: must be in [0, 2]"), std::string::npos) << r.err;
  r = run({"eval", d.string(), "--render", (dir_ / "missing" / "a.svg").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--render"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "a.svg"));
}

// The width and height a PNG file's IHDR chunk records (0, 0 when it is no PNG).
std::pair<unsigned, unsigned> png_size(const std::string& png) {
  if (png.size() < 24 || png.compare(1, 3, "PNG") != 0) return {0, 0};
  const auto be32 = [&](std::size_t at) {
    unsigned v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(png[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

bool rsvg_convert_installed() {
  return std::system("command -v rsvg-convert >/dev/null 2>&1") == 0;
}

// Issue 27, item 2: a .png is a PNG (a still: a PNG does not play), or refused by name; any
// other suffix is refused. Nothing is written under another format's name.
TEST_F(Render, PngIsAPngOrRefusedNamingTheFlag) {
  const fs::path d = small_run("run", 2);
  Result r = run({"eval", d.string(), "--episodes", "1", "--render", (dir_ / "episode.pdf").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--render: " + (dir_ / "episode.pdf").string() + ": writes SVG or PNG"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "episode.pdf"));
  // No converter on the PATH: refused before any episode runs.
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", (dir_ / "no-tools").c_str(), 1);
  r = run({"eval", d.string(), "--episodes", "1", "--render", (dir_ / "episode.png").string()});
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--render: " + (dir_ / "episode.png").string() + ": a PNG needs rsvg-convert"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(dir_ / "episode.png"));

  if (!rsvg_convert_installed()) GTEST_SKIP() << "rsvg-convert (package librsvg2-bin) is not installed";
  r = run({"eval", d.string(), "--episodes", "1", "--render", (dir_ / "episode.png").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("a still of step 0"), std::string::npos) << r.out;
  const auto [width, height] = png_size(slurp(dir_ / "episode.png"));
  // The picture's own size: the SVG's width and height in pixels.
  r = run({"eval", d.string(), "--episodes", "1", "--render", (dir_ / "episode.svg").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string svg = slurp(dir_ / "episode.svg");
  EXPECT_EQ(width,
            static_cast<unsigned>(std::lround(attribute_number(svg.substr(0, svg.find('>')), "width"))));
  EXPECT_EQ(height,
            static_cast<unsigned>(std::lround(attribute_number(svg.substr(0, svg.find('>')), "height"))));
  // Nothing temporary is left beside it.
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

// Issue 27, item 3: --frame K is the animation's frame K alone, --filmstrip N shows N steps
// from the first to the last side by side; neither animates.
TEST_F(Render, FrameAndFilmstripDrawStills) {
  std::size_t steps = 0;
  const std::string animated =
      render(manifests + "/cartpole-classic-ppois.toml", {"run.horizon=40"}, 0, &steps);
  ASSERT_GE(steps, 6u);
  const auto all = frames(animated);
  ASSERT_EQ(all.size(), steps + 1);
  const fs::path d = dir_ / "run";
  const auto still = [&](const std::vector<std::string>& flags) {
    std::vector<std::string> args = {"eval", d.string(), "--episodes",
                                     "1",    "--render", (dir_ / "still.svg").string()};
    args.insert(args.end(), flags.begin(), flags.end());
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    const std::string text = slurp(dir_ / "still.svg");
    EXPECT_EQ(xml_problem(text), "");
    EXPECT_EQ(text.find("<animate"), std::string::npos);
    return text;
  };
  const auto without_animation = [](std::string body) {
    const std::size_t at = body.find("<animate ");
    return at == std::string::npos ? body : body.erase(at, body.find("/>", at) + 3 - at);
  };
  auto f = frames(still({"--frame", "5"}));
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].step, 5u);
  EXPECT_EQ(f[0].body, without_animation(all[5].body));
  f = frames(still({"--frame", "-1"}));
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].step, steps);
  EXPECT_EQ(f[0].body, without_animation(all[steps].body));

  const std::string strip = still({"--filmstrip", "4"});
  f = frames(strip);
  ASSERT_EQ(f.size(), 4u);
  const std::vector<std::size_t> expected = {0, (steps + 1) / 3, (2 * steps + 1) / 3, steps};
  for (std::size_t j = 0; j < 4; ++j) {
    EXPECT_EQ(f[j].step, expected[j]) << j;
    EXPECT_EQ(f[j].body, without_animation(all[expected[j]].body)) << j;
  }
  std::size_t panels = 0;
  for (std::size_t at = strip.find("class=\"panel\""); at != std::string::npos;
       at = strip.find("class=\"panel\"", at + 1))
    ++panels;
  EXPECT_EQ(panels, 4u);
  // Four pictures wide.
  const double one = attribute_number(animated.substr(0, animated.find('>')), "width");
  EXPECT_NEAR(attribute_number(strip.substr(0, strip.find('>')), "width"), 4 * one + 3 * 8, 0.01);

  // Bad values are refused by name, and nothing is written.
  fs::remove(dir_ / "still.svg");
  const std::string last = std::to_string(steps);
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{"--frame", std::to_string(steps + 1)}, "--frame: must be in [0, " + last + "]"},
      {{"--frame", "-" + std::to_string(steps + 2)}, "--frame: must be in [0, " + last + "]"},
      {{"--filmstrip", "1"}, "--filmstrip: must be in [2, 32]"},
      {{"--filmstrip", "33"}, "--filmstrip: must be in [2, 32]"},
      {{"--filmstrip", "3", "--frame", "2"}, "--filmstrip: and --frame exclude each other"},
      {{"--frame", "x"}, "--frame"}};
  for (const auto& [flags, message] : bad) {
    std::vector<std::string> args = {"eval", d.string(), "--episodes",
                                     "1",    "--render", (dir_ / "still.svg").string()};
    args.insert(args.end(), flags.begin(), flags.end());
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << flags[0] << " " << flags[1];
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "still.svg")) << flags[0] << " " << flags[1];
  }
  Result r = run({"eval", d.string(), "--frame", "2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--frame: chooses the step --render draws"), std::string::npos) << r.err;
  r = run({"eval", d.string(), "--filmstrip", "2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--filmstrip: "), std::string::npos) << r.err;

  if (!rsvg_convert_installed()) GTEST_SKIP() << "rsvg-convert (package librsvg2-bin) is not installed";
  r = run(
      {"eval", d.string(), "--episodes", "1", "--render", (dir_ / "strip.png").string(), "--filmstrip", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("a filmstrip of steps 0 "), std::string::npos) << r.out;
  EXPECT_EQ(png_size(slurp(dir_ / "strip.png")).first, static_cast<unsigned>(std::lround(3 * one + 2 * 8)));
}

TEST_F(Render, AFilmstripLongerThanTheEpisodeIsRefused) {
  std::size_t steps = 0;
  render(walk_manifest(5), {}, 0, &steps);
  ASSERT_EQ(steps, 5u);
  const Result r = run({"eval", (dir_ / "run").string(), "--episodes", "1", "--render",
                        (dir_ / "strip.svg").string(), "--filmstrip", "7"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(
      r.err.find("--filmstrip: must be at most 6, the states after reset and after each step: episode 0 "
                 "has 5 steps"),
      std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "strip.svg"));
}

// Headless Chromium (Debian's `chromium`, not part of the Quick start): a screenshot in
// the middle of the animation differs from one at its start.
TEST_F(Render, PlaysInChromium) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) GTEST_SKIP() << "chromium is not installed";
  std::size_t steps = 0;
  // The LQG never ends before its horizon; it draws its state as a point, 30 steps per second.
  const std::string svg = render(manifests + "/lqg-ppois.toml", {"run.horizon=60"}, 0, &steps);
  ASSERT_EQ(steps, 60u);
  // Chromium's clock for SMIL is not the budget alone (loading takes real time), so the
  // moment of a screenshot is known only roughly. The test therefore shows, first, that
  // screenshots are reproducible where nothing moves (the same file without its <animate>
  // elements, at both moments), and then that the animated file changes between them.
  std::string still = svg;
  for (std::size_t at = still.find("<animate "); at != std::string::npos; at = still.find("<animate ", at))
    still.erase(at, still.find("/>", at) + 2 - at);
  { std::ofstream(dir_ / "still.svg") << still; }
  const auto shot = [&](const std::string& file, const std::string& name, int budget_ms) {
    const fs::path png = dir_ / name;
    const std::string command =
        "chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
        "--user-data-dir=" +
        (dir_ / ("profile-" + name)).string() +
        " --window-size=800,560 --virtual-time-budget=" + std::to_string(budget_ms) +
        " --screenshot=" + png.string() + " file://" + (dir_ / file).string() + " >" +
        (dir_ / (name + ".log")).string() + " 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << command << "\n" << slurp(dir_ / (name + ".log"));
    return slurp(png);
  };
  const int middle_ms = static_cast<int>(0.5 * static_cast<double>(steps) / 30.0 * 1000.0);
  const std::string still_start = shot("still.svg", "still-start.png", 10);
  const std::string still_middle = shot("still.svg", "still-middle.png", middle_ms);
  const std::string start = shot("episode.svg", "start.png", 10);
  const std::string middle = shot("episode.svg", "middle.png", middle_ms);
  ASSERT_FALSE(still_start.empty());
  ASSERT_FALSE(middle.empty());
  // (Compared as booleans: gtest would print the PNG bytes.)
  EXPECT_TRUE(still_start == still_middle)
      << "a still picture's screenshots differ: the comparison means nothing";
  EXPECT_FALSE(start == middle) << "the animation did not move";
  EXPECT_FALSE(still_middle == middle) << "mid-animation shows the first frame";
}

}  // namespace
}  // namespace workflow
