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

#include "checkpoint/atomic_file.hpp"
#include "checkpoint/checkpoint.hpp"
#include "child_pool.hpp"
#include "child_runs.hpp"
#include "commands.hpp"
#include "core/count.hpp"
#include "core/errors.hpp"
#include "core/regular_file.hpp"
#include "csv_table.hpp"
#include "learning_curve_figure.hpp"
#include "loading.hpp"
#include "run/run_lock.hpp"
#include "statistics.hpp"
#include "stop_signals.hpp"
#include "study_file.hpp"

namespace pois::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* plan_file = "study.toml";
constexpr const char* identity_file = "curve.txt";
constexpr const char* cost_file = "cost.csv";
constexpr const char* cost_header = "command,wall_s,user_s,system_s,exit_code";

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
    << "[study]\ndescription = " << toml_string(s.description) << "\n";
  for (const auto& f : s.figures) {
    o << "\n[[figure]]\nname = " << toml_string(f.name) << "\ntitle = " << toml_string(f.title) << "\n";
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
  std::error_code ec;
  if (!fs::exists(run / "progress.csv", ec)) return false;
  if (is_complete(run, iterations)) return true;
  try {
    return CsvTable::read(run / "progress.csv").rows.size() >= iterations;
  } catch (const InputError&) {
    return false;  // a damaged tail: resume repairs it
  }
}

struct Job {
  std::size_t figure, curve;
  std::uint64_t seed;
};

struct Cost {
  double wall_s = 0, cpu_s = 0;
};

// One cell of cost.csv that must be a number: non-negative and finite (seconds, or an exit
// code), written whole. Throws naming the cell.
double cost_cell(const std::string& cell, const SourceLocation& where, const char* column) {
  char* end = nullptr;
  const double v = cell.empty() ? 0 : std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v) || v < 0)
    throw InputError(where, std::string(column) + " '" + cell + "' is not a non-negative number");
  return v;
}

// Sums the invocations of cost.csv (written by append_cost). A run without one has cost
// nothing yet; a damaged one is refused, naming the line, since final.csv would otherwise
// report a cost that is not the runs'.
Cost read_cost(const fs::path& run) {
  Cost c;
  const fs::path file = run / cost_file;
  std::error_code ec;
  if (!fs::exists(file, ec)) return c;
  std::istringstream in(read_regular_file(file, Links::follow));  // a FIFO would block the study
  std::string line;
  if (!std::getline(in, line) || line != cost_header)
    throw InputError({file.string(), 1, 1},
                     std::string("is not a study cost file (its first line is not '") + cost_header + "')");
  static constexpr const char* columns[] = {"command", "wall_s", "user_s", "system_s", "exit_code"};
  for (std::uint32_t number = 2; std::getline(in, line); ++number) {
    std::vector<double> v;
    std::size_t start = 0;
    for (std::size_t k = 0; k < std::size(columns); ++k) {
      const std::size_t comma = line.find(',', start);
      const bool last = k + 1 == std::size(columns);
      const SourceLocation where{file.string(), number, static_cast<std::uint32_t>(start + 1)};
      if (last ? comma != std::string::npos : comma == std::string::npos)
        throw InputError(where, "has " + std::string(last ? "more" : "fewer") +
                                    " cells than the 5 of 'command,wall_s,user_s,system_s,exit_code'");
      const std::string cell = line.substr(start, last ? std::string::npos : comma - start);
      if (k == 0 && cell != "run" && cell != "resume")
        throw InputError(where, "command '" + cell + "' is neither run nor resume");
      if (k > 0) v.push_back(cost_cell(cell, where, columns[k]));
      start = comma + 1;
    }
    c.wall_s += v[0], c.cpu_s += v[1] + v[2];
  }
  return c;
}

void append_cost(const fs::path& run, const std::string& command, double wall, const rusage& ru, int code) {
  const fs::path file = run / cost_file;
  std::error_code ec;
  const bool fresh = !fs::exists(file, ec);
  std::ofstream out(file, std::ios::binary | std::ios::app);
  if (fresh) out << cost_header << "\n";
  auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  out << command << "," << csv_number(wall) << "," << csv_number(seconds(ru.ru_utime)) << ","
      << csv_number(seconds(ru.ru_stime)) << "," << code << "\n";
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

int study_command(const StudyOptions& o) {
  Study study, plan;
  const fs::path out(o.out);
  std::optional<RunLock> lock;
  try {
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
          load_experiment(c.manifest.string(), check);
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

  // Seed-major order: seed k of every curve before seed k + 1 of any.
  std::vector<Job> jobs;
  std::int64_t most_seeds = 0;
  for (const auto& f : study.figures)
    for (const auto& c : f.curves) most_seeds = std::max(most_seeds, c.seeds);
  for (std::int64_t k = 0; k < most_seeds; ++k)
    for (std::size_t fi = 0; fi < study.figures.size(); ++fi)
      for (std::size_t ci = 0; ci < study.figures[fi].curves.size(); ++ci) {
        const StudyCurve& c = study.figures[fi].curves[ci];
        if (k < c.seeds) jobs.push_back({fi, ci, c.first_seed + static_cast<std::uint64_t>(k)});
      }
  const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t parallel = std::max<std::size_t>(
      1, std::min<std::size_t>(jobs.size(), o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : cores));
  const std::size_t threads = std::max<std::size_t>(1, cores / parallel);
  std::printf("study %s: %s, %s, %zu at a time -> %s\n", o.file.c_str(),
              count(study.figures.size(), "figure").c_str(), count(jobs.size(), "run").c_str(), parallel,
              out.string().c_str());
  std::fflush(stdout);

  const std::atomic<bool>& stop = install_stop_signals();
  std::size_t next = 0, failed = 0, interrupted = 0, kept = 0;
  auto name = [&](const Job& j) {
    return study.figures[j.figure].name + "/" + study.figures[j.figure].curves[j.curve].directory + " seed " +
           std::to_string(j.seed);
  };
  auto run_directory = [&](const Job& j) {
    const StudyFigure& f = study.figures[j.figure];
    return seed_directory(curve_directory(out, f, f.curves[j.curve]), j.seed);
  };
  try {
    ChildPool pool(parallel);
    while (next < jobs.size() || !pool.empty()) {
      while (!stop.load() && pool.has_room() && next < jobs.size()) {
        const std::size_t k = next++;
        const StudyCurve& c = study.figures[jobs[k].figure].curves[jobs[k].curve];
        const fs::path dir = run_directory(jobs[k]);
        const auto budget = static_cast<std::size_t>(c.iterations);
        if (has_rows(dir, budget)) {
          ++kept;
          continue;
        }
        fs::create_directories(dir);
        const ChildRun run = child_run(dir, c.manifest.string(), c.overrides, jobs[k].seed, budget, threads);
        pool.start(k, run, dir / "pois.log");
        std::printf("%s: %s\n", name(jobs[k]).c_str(), run.resume ? "resumed" : "started");
        std::fflush(stdout);
      }
      if (pool.empty()) break;
      const ChildEnd end = pool.wait(stop);
      const Job& j = jobs[end.job];
      const fs::path dir = run_directory(j);
      append_cost(dir, end.resumed ? "resume" : "run", end.wall_s, end.usage, end.code);
      if (end.code == 0) {
        std::printf("%s: complete\n", name(j).c_str());
      } else if (end.interrupted()) {
        ++interrupted;
        std::printf("%s: interrupted (checkpoint kept)\n", name(j).c_str());
      } else {
        ++failed;
        std::printf("%s: failed %s, see %s\n", name(j).c_str(), end.how().c_str(),
                    (dir / "pois.log").string().c_str());
      }
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::cerr << "pois: study failed: " << e.what() << "\n";
    return exit_failure;
  }
  if (kept) std::printf("%s already had their budget, kept\n", count(kept, "run").c_str());
  if (stop.load() || interrupted) {
    std::printf("study interrupted; run the same pois study command again to continue it\n");
    return 128 + (stop_signal() ? stop_signal() : SIGINT);
  }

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
    std::printf("final values: %s\n", (out / "final.csv").string().c_str());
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
