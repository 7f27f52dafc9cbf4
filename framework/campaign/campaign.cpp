#include "campaign/campaign.hpp"

#include <algorithm>
#include <chrono>
#include <map>

#include "campaign/cost.hpp"
#include "campaign/experiment_match.hpp"
#include "campaign/output_directory.hpp"

namespace pois::campaign {

namespace fs = std::filesystem;

fs::path Plan::directory(const PlannedRun& r) const {
  return seed_directory(groups[r.group].directory, r.seed);
}

std::string Plan::name(const PlannedRun& r) const {
  const std::string& g = groups[r.group].name;
  return (g.empty() ? "" : g + " ") + "seed " + std::to_string(r.seed);
}

Plan seed_major(std::vector<RunGroup> groups) {
  Plan p;
  std::uint64_t most = 0;
  for (const auto& g : groups) most = std::max(most, g.seeds);
  if (groups.size() == 1) {
    // One group (a sweep): no table, whatever its number of seeds.
    p.size = groups[0].seeds;
    const std::uint64_t first = groups[0].first_seed;
    p.run = [first](std::uint64_t k) { return PlannedRun{0, first + k}; };
  } else {
    auto order = std::make_shared<std::vector<PlannedRun>>();
    for (std::uint64_t k = 0; k < most; ++k)
      for (std::size_t g = 0; g < groups.size(); ++g)
        if (k < groups[g].seeds) order->push_back({g, groups[g].first_seed + k});
    p.size = order->size();
    p.run = [order](std::uint64_t k) { return (*order)[k]; };
  }
  p.groups = std::move(groups);
  return p;
}

void check_existing_runs(const Plan& plan) {
  ExperimentMatch match;
  for (std::size_t gi = 0; gi < plan.groups.size(); ++gi) {
    const RunGroup& g = plan.groups[gi];
    std::error_code ec;
    if (!fs::is_directory(g.directory, ec)) continue;
    // The planned seeds that have a directory, in seed order (the message names the first).
    std::map<std::uint64_t, fs::path> found;
    for (const auto& entry : fs::directory_iterator(g.directory, ec)) {
      const std::string n = entry.path().filename().string();
      if (n.rfind("seed-", 0) != 0 || n.size() == 5 || n.size() > 24) continue;
      std::uint64_t s = 0;
      bool digits = true;
      for (std::size_t i = 5; i < n.size() && digits; ++i) {
        digits = n[i] >= '0' && n[i] <= '9' && s <= (UINT64_MAX - 9) / 10;
        s = s * 10 + static_cast<std::uint64_t>(n[i] - '0');
      }
      if (digits && s >= g.first_seed && s - g.first_seed < g.seeds) found.emplace(s, entry.path());
    }
    for (const auto& [s, dir] : found)
      match.check(
          g.manifest, g.overrides, s, dir,
          (g.name.empty() ? "" : g.name + " ") + "seed " + std::to_string(s) + " (" + dir.string() + ")");
  }
}

ChildRun child_run(const Plan& plan, const PlannedRun& run, const RunInspection& found,
                   const CampaignSettings& settings) {
  const RunGroup& g = plan.groups[run.group];
  const fs::path dir = plan.directory(run);
  ChildRun r;
  r.args.push_back(settings.executable.string());
  const std::string budget = "run.iterations=" + std::to_string(g.iterations);
  r.resume = found.checkpoint;
  if (r.resume) {
    r.args.insert(r.args.end(), {"resume", dir.string(), "--quiet", "--set", budget});
  } else {
    r.args.insert(r.args.end(), {"run", g.manifest.string(), "--out", dir.string(), "--quiet", "--force"});
    for (const auto& s : g.overrides.items()) r.args.insert(r.args.end(), {"--set", s.assignment});
    r.args.insert(r.args.end(), {"--set", "run.seed=" + std::to_string(run.seed), "--set", budget});
  }
  if (settings.threads > 0 && !g.overrides.sets("run.threads"))
    r.args.insert(r.args.end(), {"--set", "run.threads=" + std::to_string(settings.threads)});
  return r;
}

Tally run_campaign(const Plan& plan, Executor& executor, const CampaignSettings& settings,
                   const std::atomic<bool>& stop, CampaignObserver& observer) {
  Tally t;
  t.planned = plan.size;
  std::map<std::uint64_t, PlannedRun> running;  // by job number: the plan's index
  auto changed = [&] {
    t.running = running.size();
    observer.progress(t);
  };
  while (t.handed_out < plan.size || !executor.empty()) {
    while (!stop.load() && executor.has_room() && t.handed_out < plan.size) {
      const std::uint64_t k = t.handed_out++;
      const PlannedRun run = plan.run(k);
      const fs::path dir = plan.directory(run);
      const RunInspection found = inspect_run(dir, plan.iterations(run));
      switch (decide(found)) {
        case Decision::keep:
          ++t.kept;
          observer.kept(run);
          changed();
          continue;
        case Decision::busy:
          ++t.busy;
          observer.busy(run, found.holder);
          changed();
          continue;
        case Decision::resume:
        case Decision::start:
          break;
      }
      const ChildRun child = child_run(plan, run, found, settings);
      try {
        fs::create_directories(dir);
        executor.start(k, child, dir / "pois.log");
      } catch (const std::exception& e) {
        // This run could not start (its directory, the process table): the others go on.
        ++t.failed;
        observer.not_started(run, e.what());
        changed();
        continue;
      }
      running[k] = run;
      ++t.started;
      observer.started(run, child.resume);
      changed();
    }
    if (executor.empty()) break;
    const auto end = executor.wait(stop, std::chrono::milliseconds(1000));
    if (!end) {
      changed();
      continue;
    }
    const PlannedRun run = running.at(end->job);
    running.erase(end->job);
    if (settings.record_cost) append_cost(plan.directory(run), *end);
    if (end->kind == EndKind::complete) {
      ++t.complete;
    } else if (end->kind == EndKind::interrupted) {
      ++t.interrupted;
      if (t.stop_signal == 0) t.stop_signal = end->code - 128;
    } else {
      ++t.failed;
    }
    observer.ended(run, *end);
    changed();
  }
  return t;
}

}  // namespace pois::campaign
