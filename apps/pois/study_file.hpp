// A study file: figures, each a set of learning curves, each curve a manifest run over
// several seeds for a budget of iterations. `pois study` runs it; `pois plot` draws it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.hpp"

namespace pois::app {

struct StudyCurve {
  std::string label;                   // legend entry, e.g. "A-POIS"
  std::string directory;               // slug of the label: FIGURE/DIRECTORY/seed-<s>/
  std::filesystem::path manifest;      // absolute
  std::vector<std::string> overrides;  // the study's `set`, then the curve's
  std::uint64_t first_seed = 1;
  std::int64_t seeds = 0;
  std::int64_t iterations = 0;
  std::optional<double> paper;  // the paper's final value, marked on the figure
  SourceLocation where;         // the [[figure.curve]] table, for messages
};

struct StudyFigure {
  std::string name;  // directory and file name
  std::string title;
  std::vector<StudyCurve> curves;
  // Normalised scores, (x - random) / (reference - random): e.g. a random policy's return
  // and the paper's best. Either every figure of a study gives both or none does.
  std::optional<double> random, reference;
};

struct Study {
  std::filesystem::path file;
  std::string description;
  std::size_t bootstrap_samples = 50000;  // resamples of every bootstrap interval
  std::vector<StudyFigure> figures;
};

// Command-line changes applied to every curve (a short version of a study).
struct StudyOverrides {
  std::optional<std::int64_t> seeds, iterations;
  std::vector<std::string> set;      // appended to every curve's overrides
  std::vector<std::string> figures;  // only these figures (empty: all)
};

// Reads and checks a study file; every refusal is an InputError at FILE:LINE:COL (or the
// flag, for `overrides`). `manifests_must_exist` false reads a finished study's plan for
// drawing, where only labels, budgets and reference values matter.
Study read_study(const std::filesystem::path& file, const StudyOverrides& overrides = {},
                 bool manifests_must_exist = true);

// "A-POIS (deep)" -> "a-pois-deep": a curve's directory name.
// The largest `seeds` and `iterations` a study (its file or --seeds, --iterations) may ask.
inline constexpr std::int64_t study_most_seeds = 1000, study_most_iterations = 100000000;

std::string slug(const std::string& label);
// Why a key=value override may not be given to a study (empty: it may): the study sets
// run.seed, run.iterations and run.output of every run itself.
std::string study_owned(const std::string& assignment);

}  // namespace pois::app
