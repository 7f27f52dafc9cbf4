// `pois study FILE --out DIR`: every curve of every figure of a study file, each seed a
// `pois run` child in DIR/<figure>/<curve>/seed-<s>/ (like `pois sweep`), all cores busy
// across curves. Seeds are handed out seed-major (seed 1 of every curve first), so an
// interrupted study has even coverage. Running the same command again skips what is done
// and resumes what is not; at the end each curve gets aggregate.csv, each figure
// DIR/<figure>.svg, and DIR/final.csv the value at the budget with its cost.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "campaign/aggregate.hpp"
#include "campaign/campaign.hpp"
#include "campaign/child_pool.hpp"
#include "campaign/cost.hpp"
#include "campaign/cost_model.hpp"
#include "campaign/csv_cells.hpp"
#include "campaign/output_directory.hpp"
#include "campaign/progress.hpp"
#include "campaign/statistics.hpp"
#include "campaign/study_statistics.hpp"
#include "campaign_execution.hpp"
#include "checkpoint/atomic_file.hpp"
#include "checkpoint/checkpoint.hpp"
#include "commands.hpp"
#include "console_progress.hpp"
#include "core/count.hpp"
#include "core/errors.hpp"
#include "core/regular_file.hpp"
#include "csv_table.hpp"
#include "learning_curve_figure.hpp"
#include "loading.hpp"
#include "run/run_lock.hpp"
#include "stop_signals.hpp"
#include "study_file.hpp"

namespace pois::app {

namespace fs = std::filesystem;
using namespace campaign;

namespace {

constexpr const char* plan_file = study_marker;
constexpr const char* identity_file = "curve.txt";

fs::path curve_directory(const fs::path& out, const StudyFigure& f, const StudyCurve& c) {
  return out / f.name / c.directory;
}

std::string toml_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The plan as run (command-line changes applied, manifests absolute): what `pois plot DIR`
// draws from.
std::string plan_toml(const Study& s) {
  std::ostringstream o;
  o << "# The study as `pois study` ran it (" << s.file.string() << ", command-line changes applied).\n"
    << "[study]\n";
  // An empty description is no key at all: the study file reader refuses an empty string.
  if (!s.description.empty()) o << "description = " << toml_string(s.description) << "\n";
  o << "bootstrap_samples = " << s.bootstrap_samples << "\n";
  for (const auto& f : s.figures) {
    o << "\n[[figure]]\nname = " << toml_string(f.name) << "\ntitle = " << toml_string(f.title) << "\n";
    if (f.random) o << "random = " << number_text(*f.random) << "\n";
    if (f.reference) o << "reference = " << number_text(*f.reference) << "\n";
    for (const auto& c : f.curves) {
      o << "\n  [[figure.curve]]\n  label = " << toml_string(c.label)
        << "\n  manifest = " << toml_string(c.manifest.string()) << "\n  seeds = " << c.seeds
        << "\n  first_seed = " << c.first_seed << "\n  iterations = " << c.iterations << "\n";
      if (c.paper) o << "  paper = " << number_text(*c.paper) << "\n";
      o << "  set = [";
      for (std::size_t i = 0; i < c.overrides.size(); ++i)
        o << (i ? ", " : "") << toml_string(c.overrides[i]);
      o << "]\n";
    }
  }
  return o.str();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// What makes a curve's runs what they are: its manifest's bytes and its overrides. Seeds
// and budget may change between invocations (more seeds, a longer budget); these may not.
std::string curve_identity(const StudyCurve& c) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : slurp(c.manifest)) h = (h ^ ch) * 1099511628211ULL;
  std::ostringstream o;
  o << "manifest " << c.manifest.string() << "\nmanifest_fnv1a " << std::hex << h << std::dec << "\n";
  for (const auto& s : c.overrides) o << "set " << s << "\n";
  return o.str();
}

// A seed's run has its budget's rows whatever its status (a longer run of an earlier,
// larger budget holds the shorter one's rows: a row depends only on the iterations before it).
bool has_rows(const fs::path& run, std::size_t iterations) {
  return read_progress_rows(run) >= iterations;
}

std::string short_count(double v) {
  char buf[32];
  if (v >= 1e4 && std::fmod(v, 1e3) == 0)
    std::snprintf(buf, sizeof buf, "%gk", v / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

struct CurveResult {
  bool ready = false;
  std::size_t seeds = 0, iterations = 0;
  double trajectories = 0, mean = 0, low = 0, high = 0;
  Cost cost;
};

CurveResult curve_result(const fs::path& dir) {
  CurveResult r;
  std::error_code ec;
  if (!fs::exists(dir / "aggregate.csv", ec)) return r;
  const CsvTable t = CsvTable::read(dir / "aggregate.csv");
  if (t.rows.empty()) return r;
  const std::string origin = (dir / "aggregate.csv").string();
  const auto& last = t.rows.back();
  r.ready = true;
  r.iterations = t.rows.size();
  r.seeds = static_cast<std::size_t>(last[t.column("seeds", origin)]);
  r.trajectories = last[t.column("episodes", origin)];
  r.mean = last[t.column("return_mean", origin)];
  r.low = last[t.column("return_ci_low", origin)];
  r.high = last[t.column("return_ci_high", origin)];
  return r;
}

}  // namespace

// statistics.csv, pairs.csv, power.csv and, with normalised scores, aggregate-scores.csv and
// profiles.svg, over the curves of the study in `dir` whose seeds all reached the budget,
// written to `into` (the study directory for `pois study`, the figure directory for `pois
// plot`). Warnings (intervals from too few seeds) go to stderr.
void write_study_statistics(const Study& study, const fs::path& dir, const fs::path& into, bool png) {
  std::vector<CurveFinals> curves;
  std::vector<FigureScale> scales;
  for (const auto& f : study.figures) {
    if (f.random && f.reference) scales.push_back({f.name, *f.random, *f.reference});
    for (const auto& c : f.curves) {
      CurveFinals finals{f.name, c.label, {}, 0};
      const fs::path cdir = curve_directory(dir, f, c);
      bool all = true;
      for (std::int64_t k = 0; k < c.seeds && all; ++k) {
        const auto v = value_at(seed_directory(cdir, c.first_seed + static_cast<std::uint64_t>(k)),
                                static_cast<std::size_t>(c.iterations));
        all = v.has_value();
        if (v) finals.finals.push_back(v->return_mean), finals.trajectories = v->episodes;
      }
      if (all) curves.push_back(std::move(finals));
    }
  }
  const StudyStatistics st = study_statistics(curves, scales, study.bootstrap_samples);
  for (const auto& w : st.warnings) std::fprintf(stderr, "pois: warning: %s\n", w.c_str());
  write_file_atomically(into / "statistics.csv", st.statistics_csv);
  write_file_atomically(into / "pairs.csv", st.pairs_csv);
  write_file_atomically(into / "power.csv", st.power_csv);
  std::printf("statistics: %s, %s, %s (%zu bootstrap samples)\n", (into / "statistics.csv").c_str(),
              (into / "pairs.csv").c_str(), (into / "power.csv").c_str(), study.bootstrap_samples);
  if (st.aggregate_scores_csv.empty()) return;
  write_file_atomically(into / "aggregate-scores.csv", st.aggregate_scores_csv);
  std::vector<Series> series;
  for (const auto& p : st.profiles)
    series.push_back({p.curve, p.tau, p.fraction, p.lo, p.hi, std::nullopt, "", ""});
  FigureAxes axes;
  axes.x_label = "normalised score tau: (return - random) / (reference - random)";
  axes.y_label = "fraction of runs with score > tau";
  axes.x_from_zero = false;
  const fs::path svg = into / "profiles.svg";
  write_file_atomically(svg, learning_curve_svg(series, axes, "Performance profiles",
                                                "over every figure's runs; 95% stratified-bootstrap bands"));
  std::printf("aggregate: %s; figure: %s\n", (into / "aggregate-scores.csv").c_str(), svg.c_str());
  if (png) convert_to_png(svg, fs::path(svg).replace_extension(".png"));
}

// Draws DIR/<figure>.svg (and .png) for every figure whose curves all have an aggregate;
// returns the number drawn. Figures go to `figures` (DIR itself for `pois study`).
std::size_t draw_study_figures(const Study& study, const fs::path& dir, const fs::path& figures, bool png) {
  std::size_t drawn = 0;
  for (const auto& f : study.figures) {
    std::vector<Series> series;
    std::string caption;
    std::optional<std::pair<std::size_t, double>> common;
    bool same = true, ready = true;
    for (const auto& c : f.curves) {
      const fs::path cdir = curve_directory(dir, f, c);
      const CurveResult r = curve_result(cdir);
      if (!r.ready) {
        ready = false;
        break;
      }
      Series s = read_series(cdir.string(), "trajectories");
      s.label = c.label;
      if (c.paper) s.reference = c.paper, s.reference_label = "paper " + c.label;
      series.push_back(std::move(s));
      const std::pair<std::size_t, double> budget{r.seeds, r.trajectories};
      if (!common) common = budget;
      same = same && *common == budget;
      caption += (caption.empty() ? "" : "; ") + c.label + " " + count(r.seeds, "seed") + ", " +
                 short_count(r.trajectories);
    }
    if (!ready) {
      std::printf("figure %s: not drawn, some curves are not finished\n", f.name.c_str());
      continue;
    }
    const std::string subtitle =
        same ? "mean and 95% Student-t interval over " + count(common->first, "seed") + "; budget " +
                   short_count(common->second) + " trajectories"
             : "mean and 95% Student-t interval over seeds; " + caption + " trajectories";
    const fs::path svg = figures / (f.name + ".svg");
    write_file_atomically(svg, learning_curve_svg(series, "trajectories", f.title, subtitle));
    std::printf("figure: %s\n", svg.string().c_str());
    if (png) {
      const std::string tool = convert_to_png(svg, fs::path(svg).replace_extension(".png"));
      if (!tool.empty())
        std::printf("figure: %s (via %s)\n", fs::path(svg).replace_extension(".png").c_str(), tool.c_str());
    }
    ++drawn;
  }
  return drawn;
}

namespace {

// The printed line of each run's fate, and the progress line: rewritten in place on a
// terminal (live_console: not under an MPI launcher), printed after every run that ends
// otherwise (a log, a cluster job's output).
class StudyLines : public CampaignObserver {
 public:
  StudyLines(const Plan& plan, std::size_t slots, bool live)
      : plan_(plan), tracker_(plan, slots), live_(live && live_console(stdout)) {}
  ~StudyLines() override { clear(); }
  void started(const PlannedRun& r, bool resumed) override { say(r, resumed ? "resumed" : "started"); }
  void busy(const PlannedRun& r, const LockHolder& h) override {
    say(r, "not started: " + plan_.directory(r).string() + " is in use by pois process " +
               std::to_string(h.pid) + (h.command.empty() ? "" : " (" + h.command + ")") +
               "; wait for it to end or stop it");
  }
  void not_started(const PlannedRun& r, const std::string& why) override {
    say(r, "failed to start: " + why);
  }
  void ended(const PlannedRun& r, const RunEnd& e) override {
    tracker_.ended(r, e);
    ended_ = true;
    if (e.kind == EndKind::complete || e.kind == EndKind::interrupted) return say(r, end_text(e));
    say(r, end_text(e) + ", see " + (plan_.directory(r) / "pois.log").string());
  }
  void progress(const Tally& t) override {
    const std::string line = progress_line(tracker_.counts(t));
    if (live_) {
      std::printf("\r\033[K%s", line.c_str());
      shown_ = true;
    } else if (ended_) {
      std::printf("%s\n", line.c_str());
    }
    ended_ = false;
    std::fflush(stdout);
  }

 private:
  void clear() {
    if (shown_) std::printf("\r\033[K");
    shown_ = false;
  }
  void say(const PlannedRun& r, const std::string& what) {
    clear();
    std::printf("%s: %s\n", plan_.name(r).c_str(), what.c_str());
    std::fflush(stdout);
  }
  const Plan& plan_;
  ProgressTracker tracker_;
  bool live_, shown_ = false, ended_ = false;
};

// The campaign's groups: one per curve of the figures this invocation runs.
std::vector<RunGroup> study_groups(const Study& study, const fs::path& out) {
  std::vector<RunGroup> groups;
  for (const auto& f : study.figures)
    for (const auto& c : f.curves) {
      RunGroup g;
      g.name = f.name + "/" + c.directory;
      g.manifest = c.manifest;
      g.overrides = Overrides(c.overrides);
      g.directory = curve_directory(out, f, c);
      g.first_seed = c.first_seed;
      g.seeds = static_cast<std::uint64_t>(c.seeds);
      g.iterations = static_cast<std::size_t>(c.iterations);
      groups.push_back(std::move(g));
    }
  return groups;
}

}  // namespace

int study_command(const StudyOptions& o) {
  if (!o.status.empty()) return study_status(o);
  return run_study(o, local_execution);
}

int run_study(const StudyOptions& o, const MakeExecution& execution) {
  Study study, plan;
  const fs::path out(o.out);
  std::optional<RunLock> lock;
  Plan runs;
  std::vector<double> work;  // per curve: steps per iteration
  try {
    if (o.file.empty()) throw InputError({"FILE", 0, 0}, "a study file is needed (or --status DIR)");
    if (o.out.empty()) throw InputError({"--out", 0, 0}, "the study directory is needed");
    if (o.jobs < 0) throw InputError({"--jobs", 0, 0}, "must be at least 1 (or 0: one per core)");
    // The same ranges as the study file's `seeds` and `iterations`.
    if (o.seeds && (*o.seeds < 1 || *o.seeds > study_most_seeds))
      throw InputError({"--seeds", 0, 0}, "must be in [1, " + std::to_string(study_most_seeds) + "]");
    if (o.iterations && (*o.iterations < 1 || *o.iterations > study_most_iterations))
      throw InputError({"--iterations", 0, 0},
                       "must be in [1, " + std::to_string(study_most_iterations) + "]");
    StudyOverrides changes;
    changes.seeds = o.seeds;
    changes.iterations = o.iterations;
    changes.set = o.overrides;
    changes.figures = o.figures;
    study = read_study(o.file, changes);
    // Every curve's manifest is built once before anything starts, so a bad one is refused
    // with its own FILE:LINE:COL and the study's curve.
    for (const auto& f : study.figures)
      for (const auto& c : f.curves) {
        std::vector<std::string> check = c.overrides;
        check.push_back("run.threads=1");
        check.push_back("run.iterations=" + std::to_string(c.iterations));
        try {
          const auto loaded = load_experiment(c.manifest.string(), check);
          work.push_back(static_cast<double>(loaded->manifest.run.episodes) *
                         static_cast<double>(loaded->manifest.run.horizon));
        } catch (const InputError& e) {
          throw InputError(e.where(), e.message() + "\n  (in curve '" + c.label + "' of figure '" + f.name +
                                          "', " + c.where.str() + ")");
        }
      }
    std::error_code ec;
    lock.emplace(lock_output_directory(o.out, "study"));
    // A curve's runs were made from one manifest and one set of overrides; refuse to mix.
    for (const auto& f : study.figures)
      for (const auto& c : f.curves) {
        const fs::path cdir = curve_directory(out, f, c);
        const std::string identity = curve_identity(c);
        if (fs::exists(cdir / identity_file, ec)) {
          if (slurp(cdir / identity_file) != identity)
            throw InputError(c.where, "curve '" + c.label + "' of figure '" + f.name +
                                          "' was started from a different manifest or set (" +
                                          (cdir / identity_file).string() + "); remove " + cdir.string() +
                                          " to start it again");
        } else {
          fs::create_directories(cdir);
          write_file_atomically(cdir / identity_file, identity);
        }
        // final.csv sums every seed's cost.csv: a damaged one is refused now, not after the runs.
        for (std::int64_t k = 0; k < c.seeds; ++k)
          read_cost(seed_directory(cdir, c.first_seed + static_cast<std::uint64_t>(k)));
      }
    std::vector<RunGroup> groups = study_groups(study, out);
    for (std::size_t g = 0; g < groups.size(); ++g) groups[g].steps_per_iteration = work[g];
    runs = seed_major(std::move(groups));
    // Every seed kept or resumed is the curve's experiment (a sweep into a curve's
    // directory would otherwise slip another algorithm's seed into its row).
    check_existing_runs(runs);
    // The plan covers every figure run in DIR so far: a --figure subset replaces only its
    // own figures, so `pois plot DIR` and final.csv still see the others.
    plan = study;
    if (!o.figures.empty() && fs::exists(out / plan_file, ec)) {
      const Study previous = read_study(out / plan_file, {}, false);
      std::vector<StudyFigure> merged;
      for (const auto& f : previous.figures) {
        bool replaced = false;
        for (const auto& g : study.figures) replaced = replaced || g.name == f.name;
        if (!replaced) merged.push_back(f);
      }
      for (const auto& g : study.figures) merged.push_back(g);
      plan.figures = std::move(merged);
    }
    write_file_atomically(out / plan_file, plan_toml(plan));
  } catch (...) {
    return report_error(std::current_exception());
  }

  CampaignExecution exec = execution(static_cast<std::size_t>(runs.size), static_cast<std::size_t>(o.jobs));
  try {
    if (exec.longest_first) runs = longest_first(runs, CostModel(runs));
  } catch (...) {
    return report_error(std::current_exception());
  }
  std::printf("study %s: %s, %s, %zu at a time -> %s\n", o.file.c_str(),
              count(study.figures.size(), "figure").c_str(), count(runs.size, "run").c_str(),
              exec.executor->slots(), out.string().c_str());
  std::fflush(stdout);

  const std::atomic<bool>& stop = install_stop_signals();
  Tally tally;
  try {
    CampaignSettings settings;
    settings.executable = exec.executable.empty() ? fs::read_symlink("/proc/self/exe") : exec.executable;
    settings.threads = exec.threads;
    settings.record_cost = true;
    StudyLines lines(runs, exec.executor->slots(), exec.live_line);
    tally = run_campaign(runs, *exec.executor, settings, stop, lines);
  } catch (const std::exception& e) {
    std::cerr << exec.command << ": study failed: " << e.what() << "\n";
    return exit_failure;
  }
  if (tally.kept) std::printf("%s already had their budget, kept\n", count(tally.kept, "run").c_str());
  if (stop.load() || tally.interrupted) {
    std::printf("study interrupted; run the same %s study command again to continue it\n",
                exec.command.c_str());
    return 128 + (stop_signal() ? stop_signal() : tally.stop_signal ? tally.stop_signal : SIGINT);
  }
  const std::uint64_t failed = tally.failed + tally.busy;

  try {
    // Aggregates of the curves whose seeds all reached the budget.
    std::ostringstream table;
    table
        << "figure,curve,seeds,iterations,trajectories,return_mean,return_ci_low,return_ci_high,paper,wall_s,"
           "cpu_s\n";
    std::size_t unfinished = 0;
    for (const auto& f : plan.figures)
      for (const auto& c : f.curves) {
        const fs::path cdir = curve_directory(out, f, c);
        bool ran = false;  // this invocation's curve (the plan may hold earlier ones)
        for (const auto& g : study.figures) ran = ran || g.name == f.name;
        std::vector<fs::path> runs;
        Cost cost;
        bool all = true;
        for (std::int64_t k = 0; k < c.seeds; ++k) {
          const fs::path run = seed_directory(cdir, c.first_seed + static_cast<std::uint64_t>(k));
          all = all && has_rows(run, static_cast<std::size_t>(c.iterations));
          const Cost rc = read_cost(run);
          cost.wall_s += rc.wall_s, cost.cpu_s += rc.cpu_s;
          runs.push_back(run);
        }
        std::error_code ec;
        if (!all && ran) {
          ++unfinished;
          fs::remove(cdir / "aggregate.csv", ec);
          continue;
        }
        if (ran) write_aggregate(cdir / "aggregate.csv", runs, static_cast<std::size_t>(c.iterations));
        const CurveResult r = curve_result(cdir);
        if (!all || !r.ready) {
          std::printf("%s/%s: not finished (an earlier invocation's curve), left out of final.csv\n",
                      f.name.c_str(), c.directory.c_str());
          continue;
        }
        table << csv_text(f.name) << "," << csv_text(c.label) << "," << r.seeds << "," << r.iterations << ","
              << csv_number(r.trajectories) << "," << csv_number(r.mean) << "," << csv_number(r.low) << ","
              << csv_number(r.high) << "," << (c.paper ? csv_number(*c.paper) : "") << ","
              << csv_number(cost.wall_s) << "," << csv_number(cost.cpu_s) << "\n";
      }
    if (failed || unfinished) {
      std::error_code ec;
      fs::remove(out / "final.csv", ec);
      std::fprintf(stderr, "pois: %s failed; %s unfinished; final.csv not written\n",
                   count(failed, "run").c_str(), count(unfinished, "curve").c_str());
      draw_study_figures(plan, out, out, o.png);
      return exit_failure;
    }
    write_file_atomically(out / "final.csv", table.str());
    draw_study_figures(plan, out, out, o.png);
    write_study_statistics(plan, out, out, o.png);
    std::printf("final values: %s\n", (out / "final.csv").string().c_str());
  } catch (...) {
    return report_error(std::current_exception());
  }
  return exit_success;
}

int study_status(const StudyOptions& o) {
  try {
    if (!o.file.empty() || !o.out.empty())
      throw InputError({"--status", 0, 0}, "reports on a study directory alone: give no study file or --out");
    const fs::path dir(o.status);
    std::error_code ec;
    if (!fs::is_regular_file(dir / plan_file, ec))
      throw InputError({"--status", 0, 0}, dir.string() + " is not a study directory (no study.toml)");
    const Study study = read_study(dir / plan_file, {}, false);
    const Plan plan = seed_major(study_groups(study, dir));
    const LockHolder holder = lock_holder(dir, false);
    std::printf(
        "study %s: %s\n", dir.string().c_str(),
        holder.pid
            ? ("written by pois process " + std::to_string(holder.pid) + " (" + holder.command + ")").c_str()
            : "no study process holds it");
    std::printf("%s\n", progress_line(read_progress(plan)).c_str());
  } catch (...) {
    return report_error(std::current_exception());
  }
  return exit_success;
}

int plot_study(const fs::path& dir, const fs::path& figures, bool png) {
  Study study;
  try {
    if (!fs::exists(dir / plan_file))
      throw InputError({dir.string(), 0, 0}, "is not a study directory (no study.toml)");
    study = read_study(dir / plan_file, {}, false);
    std::error_code ec;
    fs::create_directories(figures, ec);
    if (ec || !fs::is_directory(figures, ec))
      throw InputError({"-o", 0, 0}, "cannot make the figure directory " + figures.string());
  } catch (...) {
    return report_error(std::current_exception());
  }
  try {
    const std::size_t drawn = draw_study_figures(study, dir, figures, png);
    write_study_statistics(study, dir, figures, png);
    if (drawn != study.figures.size()) {
      std::fprintf(stderr, "pois: %zu of %s drawn; run the study to the end first\n", drawn,
                   count(study.figures.size(), "figure").c_str());
      return exit_failure;
    }
  } catch (...) {
    return report_error(std::current_exception());
  }
  return exit_success;
}

}  // namespace pois::app
