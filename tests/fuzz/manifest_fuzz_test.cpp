// Mutants of every shipped manifest (apps/manifests/**), validated in process as
// `pois validate` does (parse, --set overrides, resolve, build the experiment): each is
// either refused with an InputError naming FILE:LINE:COL or the --set flag, or accepted
// and then really valid (finite values, the resolved copy resolves to itself). Nothing
// else may escape: no std::bad_alloc, no component exception, no crash. A mutant that
// sets inf or nan anywhere must be refused (no shipped parameter allows it).
//
// POIS_FUZZ_MUTANTS mutants per manifest, tests named POIS_FUZZ_SUITE (a short run in the
// default suite, the full one labelled fuzz-long).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/errors.hpp"
#include "manifest/document.hpp"
#include "manifest/resolve.hpp"
#include "manifest_mutants.hpp"
#include "run/experiment.hpp"

namespace fs = std::filesystem;
using namespace pois;

namespace {

constexpr std::uint64_t fuzz_seed = 20261215;

std::vector<fs::path> shipped_manifests() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(POIS_MANIFEST_DIR))
    if (e.is_regular_file() && e.path().extension() == ".toml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Built {
  std::unique_ptr<Registry> registry;
  ResolvedManifest manifest;
  std::unique_ptr<Experiment> experiment;
};

// What `pois validate` does with a file's text and its overrides.
std::unique_ptr<Built> validate(const std::string& text, const std::string& source, const fs::path& dir,
                                const std::vector<std::string>& overrides) {
  auto b = std::make_unique<Built>();
  ManifestDocument doc = ManifestDocument::parse_string(text, source, dir);
  for (const auto& o : overrides) doc.apply_override(o);
  b->registry = std::make_unique<Registry>(plugin_directories(doc));
  b->manifest = resolve_manifest(doc, *b->registry);
  b->experiment = std::make_unique<Experiment>(b->manifest);
  return b;
}

bool all_finite(const Params& p) {
  for (const auto& [name, v] : p.values()) {
    if (const double* x = std::get_if<double>(&v); x && !std::isfinite(*x)) return false;
    if (const auto* l = std::get_if<std::vector<double>>(&v))
      for (double x : *l)
        if (!std::isfinite(x)) return false;
  }
  return true;
}

// "" when `e` names a place the mutant has: a position in the file, or one of its flags.
std::string misplaced(const InputError& e, const std::string& source, std::size_t lines,
                      const std::vector<std::string>& overrides) {
  const SourceLocation& w = e.where();
  const std::string what = e.what();
  if (what.rfind(w.str() + ": ", 0) != 0) return "the message does not start with its location";
  if (w.line == 0) {
    for (const auto& o : overrides)
      if (w.file == "--set " + o) return {};
    return "names neither a position nor one of the --set flags";
  }
  if (w.file != source) return "names another file";
  if (w.line > lines + 1 || w.column == 0) return "names a position outside the file";
  return {};
}

// POIS_FUZZ_VERBOSE=1 prints every mutant and its outcome.
bool verbose() {
  static const bool v = std::getenv("POIS_FUZZ_VERBOSE") != nullptr;
  return v;
}

struct Tally {
  std::size_t accepted = 0, refused = 0;
};

void fuzz_manifest(const fs::path& path, std::uint64_t file_index, std::uint64_t mutants, Tally& tally) {
  const std::string original = slurp(path);
  const std::string source = path.string();
  const fuzz::MutantMaker maker(original, fuzz_seed, file_index);
  for (std::uint64_t k = 0; k < mutants; ++k) {
    const fuzz::Mutant m = maker.make(k);
    const std::string label =
        path.filename().string() + " mutant " + std::to_string(k) + ": " + m.description;
    const std::size_t lines = fuzz::split_lines(m.text).size();
    try {
      auto b = validate(m.text, source, path.parent_path(), m.overrides);
      ++tally.accepted;
      EXPECT_FALSE(m.non_finite) << label << ": a non-finite value was accepted";
      const ResolvedManifest& r = b->manifest;
      EXPECT_TRUE(std::isfinite(r.run.gamma)) << label;
      EXPECT_TRUE(all_finite(r.algorithm_settings)) << label;
      for (const auto& c : r.components) EXPECT_TRUE(all_finite(c.params)) << label << " [" << c.slot << "]";
      // The run directory's copy must stand on its own and say the same.
      const std::string copy = to_toml(r);
      auto again = validate(copy, "copy.toml", path.parent_path(), {});
      const std::string again_text = to_toml(again->manifest);
      EXPECT_EQ(again_text.substr(again_text.find('\n')), copy.substr(copy.find('\n'))) << label;
      if (verbose()) std::printf("accepted  %s\n", label.c_str());
    } catch (const InputError& e) {
      ++tally.refused;
      if (verbose()) std::printf("refused   %s\n          %s\n", label.c_str(), e.what());
      const std::string why = misplaced(e, source, lines, m.overrides);
      EXPECT_TRUE(why.empty()) << label << ": " << why << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << label << ": escaped as " << typeid(e).name() << " (exit 1): " << e.what();
    } catch (...) {
      ADD_FAILURE() << label << ": an unknown exception escaped";
    }
    if (::testing::Test::HasFailure()) return;  // one mutant's report is enough
  }
}

}  // namespace

TEST(POIS_FUZZ_SUITE, EveryMutantIsRefusedWithItsPlaceOrReallyValid) {
  const auto manifests = shipped_manifests();
  ASSERT_GE(manifests.size(), 10u);
  Tally tally;
  for (std::size_t i = 0; i < manifests.size(); ++i) {
    fuzz_manifest(manifests[i], i, POIS_FUZZ_MUTANTS, tally);
    if (HasFailure()) break;
  }
  // Both outcomes occur: the mutants are neither all harmless nor all broken.
  EXPECT_GT(tally.accepted, 0u);
  EXPECT_GT(tally.refused, tally.accepted);
  std::printf("%zu manifests, %zu mutants: %zu refused, %zu accepted\n", manifests.size(),
              tally.accepted + tally.refused, tally.refused, tally.accepted);
}

TEST(POIS_FUZZ_SUITE, MutantsAreTheSameEveryRun) {
  const auto manifests = shipped_manifests();
  const std::string text = slurp(manifests.front());
  const fuzz::MutantMaker a(text, fuzz_seed, 0), b(text, fuzz_seed, 0);
  for (std::uint64_t k = 0; k < 50; ++k) {
    EXPECT_EQ(a.make(k).text, b.make(k).text);
    EXPECT_EQ(a.make(k).overrides, b.make(k).overrides);
  }
}
