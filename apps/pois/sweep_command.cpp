// `pois sweep`: one `pois run` child process per seed, J at a time, each in
// OUT/seed-<s>/ with its console output in OUT/seed-<s>/pois.log, then OUT/aggregate.csv.
// Processes keep seeds apart (a crash loses one seed) and get signals like any run: on
// Ctrl-C each child checkpoints; the same sweep command later resumes them and keeps the
// complete ones. The plan, the decisions and the children are the campaign module's.
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <thread>

#include "campaign/aggregate.hpp"
#include "campaign/campaign.hpp"
#include "campaign/child_pool.hpp"
#include "campaign/output_directory.hpp"
#include "campaign_execution.hpp"
#include "checkpoint/atomic_file.hpp"
#include "commands.hpp"
#include "core/count.hpp"
#include "core/errors.hpp"
#include "loading.hpp"
#include "manifest/document.hpp"
#include "run/run_lock.hpp"
#include "stop_signals.hpp"

namespace pois::app {

namespace fs = std::filesystem;
using namespace campaign;

namespace {

// Prints what happens to each seed, a line each.
class SweepLines : public CampaignObserver {
 public:
  explicit SweepLines(const Plan& plan) : plan_(plan) {}
  void kept(const PlannedRun& r) override { say(r, "already complete, kept"); }
  void started(const PlannedRun& r, bool resumed) override { say(r, resumed ? "resumed" : "started"); }
  void busy(const PlannedRun& r, const LockHolder& h) override {
    say(r, "not started: " + plan_.directory(r).string() + " is in use by pois process " +
               std::to_string(h.pid) + (h.command.empty() ? "" : " (" + h.command + ")"));
  }
  void not_started(const PlannedRun& r, const std::string& why) override {
    say(r, "failed to start: " + why);
  }
  void ended(const PlannedRun& r, const RunEnd& e) override {
    if (e.kind == EndKind::complete || e.kind == EndKind::interrupted) return say(r, end_text(e));
    say(r, end_text(e) + ", see " + (plan_.directory(r) / "pois.log").string());
  }

 private:
  void say(const PlannedRun& r, const std::string& what) {
    std::printf("%s: %s\n", plan_.name(r).c_str(), what.c_str());
    std::fflush(stdout);
  }
  const Plan& plan_;
};

}  // namespace

CampaignExecution local_execution(std::size_t runs, std::size_t jobs) {
  const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  CampaignExecution e;
  const std::size_t parallel = std::max<std::size_t>(1, std::min(runs, jobs > 0 ? jobs : cores));
  e.executor = std::make_unique<ChildPool>(parallel);
  // Jobs x threads stays within the cores (at least one thread each).
  e.threads = std::max<std::size_t>(1, cores / parallel);
  return e;
}

int sweep_command(const SweepOptions& o) {
  return run_sweep(o, local_execution);
}

int run_sweep(const SweepOptions& o, const MakeExecution& execution) {
  const fs::path out(o.out);
  std::optional<RunLock> lock;
  Plan plan;
  bool own_threads = false;
  try {
    if (o.jobs < 0) throw InputError({"--jobs", 0, 0}, "must be at least 1 (or 0: one per core)");
    for (const auto& s : o.overrides)
      if (ManifestDocument::override_path(s) == "run.output")
        throw InputError({"--set " + s, 0, 0},
                         "run.output is the sweep's to set: seed s runs in OUT/seed-<s> (--out)");
    std::vector<std::string> check = o.overrides;
    check.push_back("run.threads=1");
    const auto loaded = load_experiment(o.manifest, check);  // refuses a bad manifest before anything starts
    check_seed_range(loaded->manifest.run.seed, o.seeds);
    refuse_sweep_in_study(o.out);
    // One sweep at a time in OUT; each seed's run also locks its own directory.
    lock.emplace(lock_output_directory(o.out, "sweep"));
    RunGroup g;
    g.manifest = o.manifest;
    g.overrides = Overrides(o.overrides);
    g.directory = out;
    g.first_seed = loaded->manifest.run.seed;
    g.seeds = static_cast<std::uint64_t>(o.seeds);
    g.iterations = static_cast<std::size_t>(loaded->manifest.run.iterations);
    own_threads = g.overrides.sets("run.threads");
    plan = seed_major({g});
    // A seed kept or resumed must be this sweep's experiment (issue 28: mixed sweeps).
    check_existing_runs(plan);
    std::string marker =
        "# pois sweep: OUT/seed-<s> are runs of this manifest and these --set values\nmanifest " +
        fs::absolute(o.manifest).lexically_normal().string() + "\n";
    for (const auto& s : o.overrides) marker += "set " + s + "\n";
    write_file_atomically(out / sweep_marker, marker);
  } catch (...) {
    return report_error(std::current_exception());
  }

  const std::uint64_t seeds = plan.size;
  CampaignExecution exec = execution(static_cast<std::size_t>(std::min<std::uint64_t>(seeds, SIZE_MAX)),
                                     static_cast<std::size_t>(o.jobs));
  const RunGroup& group = plan.groups[0];
  std::printf(
      "sweep %s: %s from %llu, %zu at a time, %s each -> %s\n", o.manifest.c_str(),
      count(seeds, "seed").c_str(), static_cast<unsigned long long>(group.first_seed), exec.executor->slots(),
      (own_threads || exec.threads == 0 ? std::string("run.threads threads") : count(exec.threads, "thread"))
          .c_str(),
      out.string().c_str());
  std::fflush(stdout);

  const std::atomic<bool>& stop = install_stop_signals();
  Tally tally;
  try {
    CampaignSettings settings;
    settings.executable = exec.executable.empty() ? fs::read_symlink("/proc/self/exe") : exec.executable;
    settings.threads = exec.threads;
    SweepLines lines(plan);
    tally = run_campaign(plan, *exec.executor, settings, stop, lines);
  } catch (const std::exception& e) {
    std::cerr << "pois: sweep failed: " << e.what() << "\n";
    return exit_failure;
  }
  if (stop.load() || tally.interrupted) {
    std::printf("sweep interrupted; run the same %s sweep command again to continue it\n",
                exec.command.c_str());
    return 128 + (stop_signal() ? stop_signal() : tally.stop_signal ? tally.stop_signal : SIGINT);
  }
  if (tally.failed || tally.busy) {
    std::fprintf(stderr, "%s: %llu of %s failed; aggregate.csv not written\n", exec.command.c_str(),
                 static_cast<unsigned long long>(tally.failed + tally.busy), count(seeds, "seed").c_str());
    return exit_failure;
  }
  try {
    std::vector<fs::path> runs;
    for (std::uint64_t k = 0; k < seeds; ++k) runs.push_back(plan.directory(plan.run(k)));
    write_aggregate(out / "aggregate.csv", runs, group.iterations);
  } catch (const std::exception& e) {
    std::cerr << "pois: " << e.what() << "\n";
    return exit_failure;
  }
  std::printf("aggregate: %s (mean and 95%% Student-t interval over %s)\n",
              (out / "aggregate.csv").string().c_str(), count(seeds, "seed").c_str());
  return exit_success;
}

}  // namespace pois::app
