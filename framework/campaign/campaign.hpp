// A campaign: many ordinary runs planned as manifest x overrides x seed (a sweep is one
// group of seeds, a study one group per curve), each decided from what its directory
// holds (run_state.hpp: keep, resume, start, or leave to the process that holds it), and
// executed by an Executor (local child processes, or MPI ranks). The commands (`pois
// sweep`, `pois study`, `pois-mpi sweep|study`) build the plan, print, and aggregate.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "campaign/executor.hpp"
#include "campaign/overrides.hpp"
#include "campaign/run_state.hpp"

namespace pois::campaign {

// Runs of one experiment but for the seed: a sweep, or a study's curve.
struct RunGroup {
  std::string name;                // for messages: "" (a sweep), "cartpole/a-pois" (a curve)
  std::filesystem::path manifest;  // the manifest file
  Overrides overrides;  // its --set values; run.seed, run.iterations and run.output are the campaign's
  std::filesystem::path directory;  // seed s runs in directory/seed-<s>
  std::uint64_t first_seed = 1;
  std::uint64_t seeds = 0;  // first_seed .. first_seed + seeds - 1
  std::size_t iterations = 0;
  double steps_per_iteration = 1;  // run.episodes x run.horizon: the cost model's unit of work
};

struct PlannedRun {
  std::size_t group = 0;
  std::uint64_t seed = 0;
};

struct Plan {
  std::vector<RunGroup> groups;
  // The runs in the order they are handed out; `run(k)` for k < size. A function, so a
  // sweep of 2^63 - 1 seeds is planned in constant memory.
  std::uint64_t size = 0;
  std::function<PlannedRun(std::uint64_t)> run;

  std::filesystem::path directory(const PlannedRun& r) const;
  std::size_t iterations(const PlannedRun& r) const { return groups[r.group].iterations; }
  // "seed 3" for a sweep, "cartpole/a-pois seed 3" for a study.
  std::string name(const PlannedRun& r) const;
};

// Seed-major order over the groups: seed k of every group before seed k + 1 of any, so a
// campaign stopped early has every group at the same number of seeds.
Plan seed_major(std::vector<RunGroup> groups);

// Before anything starts: every run directory of the plan that already holds a run is
// compared with the plan (experiment_match.hpp). Throws InputError naming the first
// that holds another experiment. Only directories that exist are read, so a plan of any
// size is checked in the time its directories take.
void check_existing_runs(const Plan& plan);

struct CampaignSettings {
  std::filesystem::path executable;  // pois, for the child command lines
  std::size_t threads = 1;           // run.threads of runs whose overrides do not set it (0: the manifest's)
  bool record_cost = false;          // append each process's cost to the run's cost.csv (studies)
};

// The command line for a run: `pois resume DIR` when it has a checkpoint, else `pois run
// MANIFEST --out DIR --force` with the group's overrides and run.seed; both to the group's
// iterations, quiet, with run.threads = settings.threads unless that is 0 or the overrides
// set it.
ChildRun child_run(const Plan& plan, const PlannedRun& run, const RunInspection& found,
                   const CampaignSettings& settings);

// What happened to the runs, as the campaign goes (the observer sees it after every change).
struct Tally {
  std::uint64_t planned = 0, kept = 0, complete = 0, interrupted = 0, failed = 0, busy = 0, started = 0;
  std::uint64_t running = 0;
  std::uint64_t handed_out = 0;  // runs decided so far (kept, started or busy)
  // The signal that stopped the first run interrupted (its exit code - 128): the command's
  // own exit code when the signal reached a run only (an MPI rank's process alone).
  int stop_signal = 0;
};

class CampaignObserver {
 public:
  virtual ~CampaignObserver() = default;
  virtual void kept(const PlannedRun&) {}
  virtual void started(const PlannedRun&, bool /*resumed*/) {}
  virtual void ended(const PlannedRun&, const RunEnd&) {}
  // Another process holds the run's lock: not started.
  virtual void busy(const PlannedRun&, const LockHolder&) {}
  // The run could not be started (counted as failed): why.
  virtual void not_started(const PlannedRun&, const std::string& /*why*/) {}
  // About once a second while runs go on, and after every change.
  virtual void progress(const Tally&) {}
};

// Hands out the plan's runs to `executor` until every one is kept, ended or busy, or
// `stop` is set (then the running ones are stopped and waited for).
Tally run_campaign(const Plan& plan, Executor& executor, const CampaignSettings& settings,
                   const std::atomic<bool>& stop, CampaignObserver& observer);

}  // namespace pois::campaign
