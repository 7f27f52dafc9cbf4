#include "study_file.hpp"

#include <cctype>
#include <cmath>
#include <limits>
#include <set>

#include "manifest/document.hpp"

namespace pois::app {

namespace fs = std::filesystem;

namespace {

// The study file's keys, so a misspelt one is refused rather than ignored.
const std::set<std::string, std::less<>> study_keys{"description", "seeds", "first_seed",
                                                    "iterations",  "set",   "bootstrap_samples"};
const std::set<std::string, std::less<>> figure_keys{"name", "title", "curve", "random", "reference"};
const std::set<std::string, std::less<>> curve_keys{"label",      "manifest",   "paper", "seeds",
                                                    "first_seed", "iterations", "set"};

class Reader {
 public:
  explicit Reader(const ManifestDocument& doc) : doc_(doc) {}

  SourceLocation at(const toml::node& node, const std::string& path) const {
    return doc_.location(node, path);
  }

  void only_known(const toml::table& t, const std::string& path,
                  const std::set<std::string, std::less<>>& known) {
    for (const auto& [key, node] : t)
      if (!known.contains(key.str())) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        throw InputError(at(node, path + std::string(key.str())),
                         "unknown key '" + std::string(key.str()) + "' (known here: " + list + ")");
      }
  }

  std::string text(const toml::table& t, std::string_view key, const std::string& path, bool required) {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) throw InputError(at(t, path), "missing '" + std::string(key) + "' (a string)");
      return "";
    }
    const auto* s = n->as_string();
    if (!s || s->get().empty())
      throw InputError(at(*n, path + std::string(key)),
                       "'" + std::string(key) + "' must be a non-empty string");
    return s->get();
  }

  std::optional<std::int64_t> integer(const toml::table& t, std::string_view key, const std::string& path,
                                      std::int64_t lo, std::int64_t hi) {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    const auto* i = n->as_integer();
    if (!i || i->get() < lo || i->get() > hi)
      throw InputError(at(*n, path + std::string(key)), "'" + std::string(key) + "' must be an integer in [" +
                                                            std::to_string(lo) + ", " + std::to_string(hi) +
                                                            "]");
    return i->get();
  }

  std::vector<std::string> strings(const toml::table& t, std::string_view key, const std::string& path) {
    std::vector<std::string> out;
    const toml::node* n = t.get(key);
    if (!n) return out;
    const auto* a = n->as_array();
    if (!a)
      throw InputError(at(*n, path + std::string(key)),
                       "'" + std::string(key) + "' must be an array of strings");
    for (const auto& e : *a) {
      const auto* s = e.as_string();
      if (!s || s->get().find('=') == std::string::npos)
        throw InputError(at(e, path + std::string(key)),
                         "each entry of '" + std::string(key) + "' must be a string key.path=value");
      if (const std::string why = study_owned(s->get()); !why.empty())
        throw InputError(at(e, path + std::string(key)), why);
      out.push_back(s->get());
    }
    return out;
  }

 private:
  const ManifestDocument& doc_;
};

constexpr std::int64_t most_seeds = study_most_seeds, most_iterations = study_most_iterations;
constexpr std::int64_t largest_seed = std::numeric_limits<std::int64_t>::max();

bool is_name(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) return false;
  return true;
}

}  // namespace

std::string study_owned(const std::string& assignment) {
  const std::string key = ManifestDocument::override_path(assignment);
  // The study writes these for every run; an override would be silently replaced.
  if (key == "run.seed")
    return "run.seed is the study's to set (seed-<s> of every curve): use 'seeds' and 'first_seed', or "
           "--seeds";
  if (key == "run.iterations")
    return "run.iterations is the study's to set (the curve's budget): use 'iterations', or --iterations";
  if (key == "run.output")
    return "run.output is the study's to set: every run goes to DIR/<figure>/<curve>/seed-<s>";
  return "";
}

std::string slug(const std::string& label) {
  std::string out;
  for (char c : label) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!out.empty() && out.back() != '-')
      out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

Study read_study(const fs::path& file, const StudyOverrides& overrides, bool manifests_must_exist) {
  const ManifestDocument doc = ManifestDocument::parse_file(file);
  Reader r(doc);
  const toml::table& root = doc.root();
  for (const auto& [key, node] : root)
    if (key.str() != "study" && key.str() != "figure")
      throw InputError(r.at(node, std::string(key.str())), "unknown table '" + std::string(key.str()) +
                                                               "' (a study file has [study] and [[figure]])");

  Study study;
  study.file = fs::absolute(file).lexically_normal();
  std::int64_t seeds = 1, first_seed = 1;
  std::vector<std::string> study_set;
  std::optional<std::int64_t> study_iterations;
  if (const toml::node* s = root.get("study")) {
    const auto* t = s->as_table();
    if (!t) throw InputError(r.at(*s, "study"), "'study' must be a table");
    r.only_known(*t, "study.", study_keys);
    study.description = r.text(*t, "description", "study.", false);
    seeds = r.integer(*t, "seeds", "study.", 1, most_seeds).value_or(1);
    first_seed = r.integer(*t, "first_seed", "study.", 0, largest_seed).value_or(1);
    study_iterations = r.integer(*t, "iterations", "study.", 1, most_iterations);
    study_set = r.strings(*t, "set", "study.");
    if (const auto b = r.integer(*t, "bootstrap_samples", "study.", 1, 10000000))
      study.bootstrap_samples = static_cast<std::size_t>(*b);
  }
  const toml::node* figures = root.get("figure");
  const auto* list = figures ? figures->as_array() : nullptr;
  if (!list || list->empty()) throw InputError(doc.start(), "a study needs at least one [[figure]]");

  std::set<std::string> figure_names;
  std::vector<SourceLocation> where_figure;
  for (std::size_t f = 0; f < list->size(); ++f) {
    const std::string fpath = "figure." + std::to_string(f) + ".";
    const auto* ft = (*list)[f].as_table();
    if (!ft) throw InputError(r.at((*list)[f], "figure"), "each 'figure' must be a table ([[figure]])");
    r.only_known(*ft, fpath, figure_keys);
    StudyFigure fig;
    fig.name = r.text(*ft, "name", fpath, true);
    if (!is_name(fig.name))
      throw InputError(r.at(*ft->get("name"), fpath + "name"),
                       "'name' is a directory and file name: letters, digits, '-' and '_' only");
    if (!figure_names.insert(fig.name).second)
      throw InputError(r.at(*ft->get("name"), fpath + "name"), "figure '" + fig.name + "' is named twice");
    fig.title = r.text(*ft, "title", fpath, false);
    if (fig.title.empty()) fig.title = fig.name;
    for (const char* key : {"random", "reference"})
      if (const toml::node* p = ft->get(key)) {
        const auto v = p->value<double>();
        if (!v || !std::isfinite(*v))
          throw InputError(r.at(*p, fpath + key),
                           "'" + std::string(key) +
                               "' must be a finite number (the figure's score of 0 or 1 "
                               "for normalised scores)");
        (std::string(key) == "random" ? fig.random : fig.reference) = *v;
      }
    if (fig.random && fig.reference && *fig.random == *fig.reference)
      throw InputError(
          r.at(*ft->get("reference"), fpath + "reference"),
          "'reference' must differ from 'random' (scores are (x - random) / (reference - random))");
    where_figure.push_back(r.at(*ft, fpath));
    const toml::node* curves = ft->get("curve");
    const auto* cl = curves ? curves->as_array() : nullptr;
    if (!cl || cl->empty())
      throw InputError(r.at(*ft, fpath), "figure '" + fig.name + "' has no [[figure.curve]]");
    std::set<std::string> dirs;
    for (std::size_t c = 0; c < cl->size(); ++c) {
      const std::string cpath = fpath + "curve." + std::to_string(c) + ".";
      const auto* ct = (*cl)[c].as_table();
      if (!ct) throw InputError(r.at((*cl)[c], cpath), "each 'curve' must be a table ([[figure.curve]])");
      r.only_known(*ct, cpath, curve_keys);
      StudyCurve curve;
      curve.where = r.at(*ct, cpath);
      curve.label = r.text(*ct, "label", cpath, true);
      curve.directory = slug(curve.label);
      if (curve.directory.empty())
        throw InputError(r.at(*ct->get("label"), cpath + "label"), "'label' needs a letter or digit");
      if (!dirs.insert(curve.directory).second)
        throw InputError(
            r.at(*ct->get("label"), cpath + "label"),
            "two curves of figure '" + fig.name + "' would share the directory '" + curve.directory + "'");
      const std::string manifest = r.text(*ct, "manifest", cpath, true);
      curve.manifest = fs::absolute(doc.base_directory() / manifest).lexically_normal();
      std::error_code ec;
      if (manifests_must_exist && !fs::is_regular_file(curve.manifest, ec))
        throw InputError(r.at(*ct->get("manifest"), cpath + "manifest"),
                         "no manifest file " + curve.manifest.string());
      if (const toml::node* p = ct->get("paper")) {
        const auto v = p->value<double>();
        if (!v || !std::isfinite(*v))
          throw InputError(r.at(*p, cpath + "paper"),
                           "'paper' must be a finite number (the paper's final value)");
        curve.paper = *v;
      }
      curve.seeds = r.integer(*ct, "seeds", cpath, 1, most_seeds).value_or(seeds);
      curve.first_seed = static_cast<std::uint64_t>(
          r.integer(*ct, "first_seed", cpath, 0, largest_seed).value_or(first_seed));
      const auto it = r.integer(*ct, "iterations", cpath, 1, most_iterations);
      if (!it && !study_iterations)
        throw InputError(curve.where,
                         "curve '" + curve.label + "' has no budget: give 'iterations' here or in [study]");
      curve.iterations = it ? *it : *study_iterations;
      curve.overrides = study_set;
      for (auto& s : r.strings(*ct, "set", cpath)) curve.overrides.push_back(std::move(s));
      // The command line's changes come last and win.
      if (overrides.seeds) curve.seeds = *overrides.seeds;
      if (overrides.iterations) curve.iterations = *overrides.iterations;
      for (const auto& s : overrides.set) {
        if (const std::string why = study_owned(s); !why.empty()) throw InputError({"--set " + s, 0, 0}, why);
        curve.overrides.push_back(s);
      }
      if (curve.seeds > 1 && curve.first_seed > static_cast<std::uint64_t>(largest_seed - (curve.seeds - 1)))
        throw InputError(curve.where, "seeds of curve '" + curve.label + "' go past the largest seed");
      fig.curves.push_back(std::move(curve));
    }
    study.figures.push_back(std::move(fig));
  }
  // Normalised scores are asked for as soon as one figure gives a scale: then every figure
  // needs both values, or the aggregate would silently leave it out.
  const StudyFigure* scaled = nullptr;
  for (const auto& f : study.figures)
    if (f.random || f.reference) scaled = scaled ? scaled : &f;
  if (scaled)
    for (std::size_t i = 0; i < study.figures.size(); ++i) {
      const StudyFigure& f = study.figures[i];
      for (const auto& [has, key] :
           {std::pair{f.random.has_value(), "random"}, {f.reference.has_value(), "reference"}})
        if (!has)
          throw InputError(where_figure[i],
                           "figure '" + f.name + "' has no '" + key +
                               "': normalised scores need 'random' and 'reference' in every figure (" +
                               (scaled == &f ? std::string("it gives the other")
                                             : "figure '" + scaled->name + "' gives them") +
                               ")");
    }
  if (!overrides.figures.empty()) {
    std::vector<StudyFigure> kept;
    for (const auto& name : overrides.figures) {
      bool found = false;
      for (const auto& f : study.figures)
        if (f.name == name) kept.push_back(f), found = true;
      if (!found) {
        std::string names;
        for (const auto& f : study.figures) names += (names.empty() ? "" : ", ") + f.name;
        throw InputError({"--figure " + name, 0, 0}, "the study has no such figure (it has " + names + ")");
      }
    }
    study.figures = std::move(kept);
  }
  return study;
}

}  // namespace pois::app
