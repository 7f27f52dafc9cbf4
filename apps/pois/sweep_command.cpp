// `pois sweep`: one `pois run` child process per seed, J at a time, each in
// OUT/seed-<s>/ with its console output in OUT/seed-<s>/pois.log, then OUT/aggregate.csv.
// Processes keep seeds apart (a crash loses one seed) and get signals like any run: on
// Ctrl-C each child checkpoints; the same sweep command later resumes them and keeps the
// complete ones.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <optional>
#include <thread>

#include "checkpoint/checkpoint.hpp"
#include "child_pool.hpp"
#include "child_runs.hpp"
#include "commands.hpp"
#include "core/count.hpp"
#include "core/errors.hpp"
#include "loading.hpp"
#include "run/run_lock.hpp"
#include "stop_signals.hpp"

namespace pois::app {

namespace fs = std::filesystem;

int sweep_command(const SweepOptions& o) {
  std::unique_ptr<Loaded> loaded;
  const fs::path out(o.out);
  std::optional<RunLock> lock;
  try {
    if (o.jobs < 0) throw InputError({"--jobs", 0, 0}, "must be at least 1 (or 0: one per core)");
    refuse_output_override(o.overrides);
    std::vector<std::string> check = o.overrides;
    check.push_back("run.threads=1");
    loaded = load_experiment(o.manifest, check);  // refuses a bad manifest before anything starts
    check_seed_range(loaded->manifest.run.seed, o.seeds);
    // One sweep at a time in OUT; each seed's run also locks its own directory.
    lock.emplace(lock_output_directory(o.out, "sweep"));
  } catch (...) {
    return report_error(std::current_exception());
  }

  const auto seeds = static_cast<std::uint64_t>(o.seeds);
  const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  const auto jobs = static_cast<std::size_t>(
      std::min<std::uint64_t>(seeds, o.jobs > 0 ? static_cast<std::uint64_t>(o.jobs) : cores));
  const bool own_threads = overrides_set(o.overrides, "run.threads");
  // Jobs x threads stays within the cores (at least one thread each).
  const std::size_t threads = std::max<std::size_t>(1, cores / jobs);
  const std::uint64_t base_seed = loaded->manifest.run.seed;
  const auto iterations = static_cast<std::size_t>(loaded->manifest.run.iterations);
  std::printf("sweep %s: %s from %llu, %zu at a time, %s each -> %s\n", o.manifest.c_str(),
              count(seeds, "seed").c_str(), static_cast<unsigned long long>(base_seed), jobs,
              (own_threads ? std::string("run.threads threads") : count(threads, "thread")).c_str(),
              out.string().c_str());
  std::fflush(stdout);
  loaded.reset();

  const std::atomic<bool>& stop = install_stop_signals();
  // Seeds are handed out one by one: nothing is kept per seed but the running ones.
  std::uint64_t handed_out = 0;
  std::size_t failed = 0, interrupted = 0;
  auto seed_dir = [&](std::uint64_t s) { return seed_directory(out, s); };

  try {
    ChildPool pool(jobs);
    while (handed_out < seeds || !pool.empty()) {
      while (!stop.load() && pool.has_room() && handed_out < seeds) {
        const std::uint64_t s = base_seed + handed_out++;
        const fs::path dir = seed_dir(s);
        fs::create_directories(dir);
        if (is_complete(dir, iterations)) {
          std::printf("seed %llu: already complete, kept\n", static_cast<unsigned long long>(s));
          continue;
        }
        const ChildRun run = child_run(dir, o.manifest, o.overrides, s, iterations, threads);
        pool.start(s, run, dir / "pois.log");
        std::printf("seed %llu: %s\n", static_cast<unsigned long long>(s),
                    run.resume ? "resumed" : "started");
        std::fflush(stdout);
      }
      if (pool.empty()) break;
      const ChildEnd end = pool.wait(stop);
      const auto s = static_cast<unsigned long long>(end.job);
      if (end.code == 0) {
        std::printf("seed %llu: complete\n", s);
      } else if (end.interrupted()) {
        ++interrupted;
        std::printf("seed %llu: interrupted (checkpoint kept)\n", s);
      } else {
        ++failed;
        std::printf("seed %llu: failed %s, see %s\n", s, end.how().c_str(),
                    (seed_dir(end.job) / "pois.log").string().c_str());
      }
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::cerr << "pois: sweep failed: " << e.what() << "\n";
    return exit_failure;
  }
  if (stop.load() || interrupted) {
    std::printf("sweep interrupted; run the same pois sweep command again to continue it\n");
    return 128 + (stop_signal() ? stop_signal() : SIGINT);
  }
  if (failed) {
    std::fprintf(stderr, "pois: %zu of %s failed; aggregate.csv not written\n", failed,
                 count(seeds, "seed").c_str());
    return exit_failure;
  }
  try {
    std::vector<fs::path> runs;
    for (std::uint64_t k = 0; k < seeds; ++k) runs.push_back(seed_dir(base_seed + k));
    write_aggregate(out / "aggregate.csv", runs, iterations);
  } catch (const std::exception& e) {
    std::cerr << "pois: " << e.what() << "\n";
    return exit_failure;
  }
  std::printf("aggregate: %s (mean and 95%% Student-t interval over %s)\n",
              (out / "aggregate.csv").string().c_str(), count(seeds, "seed").c_str());
  return exit_success;
}

}  // namespace pois::app
