#include "mpi_commands.hpp"
#include "distributed/packed_fields.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "campaign_execution.hpp"
#include "checkpoint/checkpoint.hpp"
#include "console_progress.hpp"
#include "core/count.hpp"
#include "core/errors.hpp"
#include "core/regular_file.hpp"
#include "default_manifest.hpp"
#include "distributed/metered_communicator.hpp"
#include "loading.hpp"
#include "manifest/document.hpp"
#include "mpi_communicator.hpp"
#include "mpi_executor.hpp"
#include "run/run_loop.hpp"
#include "stop_signals.hpp"

namespace pois::app {

namespace fs = std::filesystem;

namespace {

int exit_code_of(const std::exception& e) {
  return dynamic_cast<const InputError*>(&e) ? exit_bad_input : exit_failure;
}

// The manifest as rank 0 read it, for every rank to parse alike (no rank but 0 needs
// the file).
struct ManifestText {
  std::string text, source, base, name;
};

ManifestText read_manifest(const std::string& manifest) {
  if (manifest.empty())
    return {default_manifest_text, std::string("<default experiment: ") + default_manifest_name + ".toml>",
            fs::current_path().string(), default_manifest_name};
  std::ifstream in(manifest, std::ios::binary);
  if (!in) throw InputError({manifest, 0, 0}, "cannot read manifest file");
  std::ostringstream text;
  text << in.rdbuf();
  std::string base = fs::path(manifest).parent_path().string();
  return {text.str(), manifest, base.empty() ? "." : base, fs::path(manifest).stem().string()};
}

// A run directory's manifest.toml, read only when it is a regular file (not a link, FIFO
// or device: InputError naming it), since the run rewrites it.
ManifestText read_run_manifest(const fs::path& directory) {
  const fs::path file = directory / "manifest.toml";
  return {read_regular_file(file, Links::refuse), file.string(), directory.empty() ? "." : directory.string(),
          file.stem().string()};
}

std::unique_ptr<Loaded> load(const ManifestText& m, const std::vector<std::string>& overrides) {
  auto l = std::make_unique<Loaded>();
  ManifestDocument doc = ManifestDocument::parse_string(m.text, m.source, m.base);
  l->name = m.name;
  for (const auto& o : overrides) doc.apply_override(o);
  l->registry = std::make_unique<Registry>(plugin_directories(doc));
  l->manifest = resolve_manifest(doc, *l->registry);
  l->experiment = std::make_unique<Experiment>(l->manifest);
  return l;
}

// Collective: each rank's setup result (0, or an exit code and its error). Rank 0 has
// printed its own error; it prints the others'. Returns the exit code all ranks use.
int agree_setup(Communicator& c, int code, const std::string& error) {
  const std::vector<std::string> all = c.all_gather(pack_fields({std::to_string(code), error}));
  int worst = 0;
  for (std::size_t r = 0; r < all.size(); ++r) {
    const std::vector<std::string> f = unpack_fields(all[r]);
    const int rc = std::stoi(f[0]);
    if (rc != 0 && r != 0 && c.rank() == 0 && worst == 0 && code == 0)
      std::cerr << "pois-mpi: rank " << r << ": " << f[1] << "\n";
    worst = std::max(worst, rc);
  }
  return worst;
}

// Rank 0 reads the manifest (and, resuming, the checkpoint) and sends them to all.
// Returns non-zero (the exit code) when rank 0 could not.
int share(Communicator& c, int code, ManifestText& m, std::string& checkpoint_text) {
  std::string bytes =
      c.rank() == 0 ? pack_fields({std::to_string(code), m.text, m.source, m.base, m.name, checkpoint_text})
                    : "";
  c.broadcast(bytes, 0);
  const std::vector<std::string> f = unpack_fields(bytes);
  m = {f[1], f[2], f[3], f[4]};
  checkpoint_text = f[5];
  return std::stoi(f[0]);
}

// The run on every rank: rank 0 records it (run_experiment), the others follow.
int execute(Communicator& c, Loaded& loaded, RunDirectory* directory, bool quiet, const Checkpoint* resume,
            const fs::path& resume_path) {
  loaded.experiment->set_communicator(&c);
  RunControl control;
  control.stop = &install_stop_signals();
  control.stop_signal = &stop_signal_number();
  control.resume = resume;
  control.resume_path = resume_path;
  control.communicator = &c;
  const int ranks = c.size();
  if (c.rank() != 0) {
    try {
      const RunOutcome o = follow_experiment(*loaded.experiment, control);
      if (o.status == "interrupted") return 128 + (o.stop_signal ? o.stop_signal : stop_signal());
      return o.status == "complete" ? exit_success : exit_failure;
    } catch (const RankFailure&) {
      return exit_failure;  // rank 0 reports it
    } catch (const std::exception& e) {
      // Outside the agreed points the others cannot hear of it: end them all.
      std::cerr << "pois-mpi: rank " << c.rank() << " failed: " << e.what() << "\n";
      MpiSession::abort(exit_failure);
    }
  }
  const fs::path& dir = directory->path();
  loaded.experiment->set_output_directory(dir.string());
  ConsoleProgress progress(stdout, live_console(stdout));
  progress.set_ranks(ranks);
  if (resume) progress.set_resumed(dir.string(), resume->measured_iterations);
  try {
    const RunOutcome o = run_experiment(*loaded.experiment, *directory, quiet ? nullptr : &progress, control);
    progress.finish();
    if (!quiet) {
      std::printf("communication: %.3f s exchanging episodes (%zu bytes sent by rank 0 for the last batch)",
                  loaded.experiment->sampler().exchange_seconds(),
                  loaded.experiment->sampler().exchange_bytes());
      if (const auto* m = dynamic_cast<const MeteredCommunicator*>(&c))
        std::printf("; rank 0 in all: %.3f s in %zu calls, %zu bytes sent", m->seconds(), m->calls(),
                    m->bytes_sent());
      std::printf("\n");
    }
    if (o.status == "interrupted") {
      // The signal may have reached another rank only: the agreed one, not this rank's.
      const int signal = o.stop_signal ? o.stop_signal : stop_signal();
      std::printf(
          "interrupted by signal %d after iteration %zu of %lld; checkpoint %s\n"
          "continue with: mpirun -n K pois-mpi resume %s (any K)\n",
          signal, o.iterations, static_cast<long long>(loaded.manifest.run.iterations),
          o.checkpoint.string().c_str(), dir.string().c_str());
      std::fflush(stdout);
      return 128 + signal;
    }
    if (o.status == "failed") {
      std::fflush(stdout);
      std::cerr << "pois-mpi: run failed: " << o.error << "\n"
                << "run directory (see summary.json and events.jsonl): " << dir.string() << "\n";
      return exit_failure;
    }
    std::printf("%s: %s, %s, %s in %.2f s on %s; last mean return %.2f\nrun directory: %s\n",
                o.status.c_str(), count(o.iterations, "iteration").c_str(),
                count(o.episodes, "episode").c_str(), count(o.timesteps, "step").c_str(), o.wall_s,
                count(ranks, "rank").c_str(), o.last_return_mean, dir.string().c_str());
    return o.status == "complete" ? exit_success : exit_failure;
  } catch (const RankFailure& e) {
    progress.finish();
    std::fflush(stdout);
    std::cerr << "pois-mpi: run failed: " << e.what() << "\n"
              << "run directory (see summary.json and events.jsonl; the last checkpoint is whole): "
              << dir.string() << "\n";
    return exit_failure;
  } catch (const std::exception& e) {
    progress.finish();
    std::fflush(stdout);
    if (dynamic_cast<const InputError*>(&e))
      std::cerr << e.what() << "\n";
    else
      std::cerr << "pois-mpi: rank 0 failed: " << e.what() << "\n"
                << "run directory (incomplete, see summary.json and events.jsonl): " << dir.string() << "\n";
    MpiSession::abort(exit_code_of(e));
  }
}

}  // namespace

int mpi_run_command(Communicator& c, const RunOptions& options) {
  ManifestText m;
  std::string no_checkpoint;
  int code = 0;
  if (c.rank() == 0) {
    try {
      m = read_manifest(options.manifest);
    } catch (...) {
      code = report_error(std::current_exception());
    }
  }
  if (const int rc = share(c, code, m, no_checkpoint); rc != 0) return rc;

  std::unique_ptr<Loaded> loaded;
  std::optional<RunDirectory> run_directory;
  std::string error;
  try {
    loaded = load(m, options.overrides);
    if (c.rank() == 0) {
      run_directory.emplace(
          lock_new_run(new_run_directory(options.out, *loaded), !options.out.empty(), options.force));
    }
  } catch (const std::exception& e) {
    error = e.what();
    code = c.rank() == 0 ? report_error(std::current_exception()) : exit_code_of(e);
  }
  if (const int rc = agree_setup(c, code, error); rc != 0) return rc;
  return execute(c, *loaded, run_directory ? &*run_directory : nullptr, options.quiet, nullptr, {});
}

int mpi_resume_command(Communicator& c, const ResumeOptions& options) {
  ManifestText m;
  std::string checkpoint_text;
  fs::path directory, latest;
  std::optional<RunDirectory> run_directory;
  int code = 0;
  if (c.rank() == 0) {
    try {
      check_resume_overrides(options.overrides);
      directory = require_run_directory(options.directory);
      run_directory.emplace(RunLock::acquire(directory, "resume"));
      latest = latest_checkpoint(directory);
      if (latest.empty())
        throw InputError({options.directory, 0, 0},
                         "the run has no checkpoint (checkpoints/iteration-*.ckpt)");
      checkpoint_text = format_checkpoint(read_checkpoint(latest));
      m = read_run_manifest(directory);
    } catch (...) {
      code = report_error(std::current_exception());
    }
  }
  if (const int rc = share(c, code, m, checkpoint_text); rc != 0) return rc;

  std::unique_ptr<Loaded> loaded;
  Checkpoint checkpoint;
  std::string error;
  try {
    checkpoint = parse_checkpoint(checkpoint_text, latest.empty() ? "checkpoint" : latest.string());
    loaded = load(m, options.overrides);
    // Here, where every rank can still agree on it: refused later, rank 0 alone would know.
    check_resumable(*loaded->experiment, directory, checkpoint);
  } catch (const std::exception& e) {
    error = e.what();
    code = c.rank() == 0 ? report_error(std::current_exception()) : exit_code_of(e);
  }
  if (const int rc = agree_setup(c, code, error); rc != 0) return rc;
  return execute(c, *loaded, run_directory ? &*run_directory : nullptr, options.quiet, &checkpoint, latest);
}

namespace {

// Rank 0 runs the command `body` with the ranks as its executor (a run each at a time,
// itself included, longest expected first); the others run what it hands out. Every rank
// exits with rank 0's code.
int over_ranks(Communicator& c, const std::function<int(const MakeExecution&)>& body) {
  const std::atomic<bool>& stop = install_stop_signals();
  int code = exit_failure;
  if (c.rank() == 0) {
    // Made first, so that its destructor releases the other ranks however the command ends.
    auto executor = std::make_unique<MpiExecutor>(c.size());
    try {
      code = body([&](std::size_t, std::size_t) {
        CampaignExecution e;
        // Each run is an ordinary `pois` process (pois-mpi itself cannot be started inside an
        // MPI job), with run.threads as the manifest or --set says.
        e.executable = fs::read_symlink("/proc/self/exe").parent_path() / "pois";
        std::error_code ec;
        if (!fs::is_regular_file(e.executable, ec))
          throw std::runtime_error("pois-mpi runs every run as " + e.executable.string() +
                                   ", which is not there (install pois beside pois-mpi)");
        e.executor = std::move(executor);
        e.threads = 0;
        e.longest_first = true;
        e.command = "pois-mpi";
        e.live_line = false;
        return e;
      });
    } catch (const std::exception& e) {
      std::cerr << "pois-mpi: " << e.what() << "\n";
      code = exit_failure;
    }
    executor.reset();
  } else {
    try {
      serve_campaign(stop);
    } catch (const std::exception& e) {
      std::cerr << "pois-mpi: rank " << c.rank() << " failed: " << e.what() << "\n";
      MpiSession::abort(exit_failure);
    }
  }
  std::string bytes = std::to_string(code);
  c.broadcast(bytes, 0);
  return std::stoi(bytes);
}

}  // namespace

int mpi_sweep_command(Communicator& c, const SweepOptions& o) {
  return over_ranks(c, [&](const MakeExecution& execution) { return run_sweep(o, execution); });
}

int mpi_study_command(Communicator& c, const StudyOptions& o) {
  if (!o.status.empty()) {
    if (c.rank() == 0)
      std::cerr << "--status: use pois study --status DIR (it reads the directory; no MPI job needed)\n";
    return exit_bad_input;
  }
  return over_ranks(c, [&](const MakeExecution& execution) { return run_study(o, execution); });
}

}  // namespace pois::app
