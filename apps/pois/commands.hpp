// The subcommands of `pois`. Each returns the process exit code: 0 success, 2 bad input,
// 1 failure while running, 128 + signal number when a signal stopped a run.
#pragma once

#include <cstdint>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pois::app {

enum ExitCode { exit_success = 0, exit_failure = 1, exit_bad_input = 2 };

struct RunOptions {
  std::string manifest;  // empty: the embedded default experiment
  std::string out;
  std::vector<std::string> overrides;
  bool force = false;
  bool quiet = false;
};

struct ResumeOptions {
  std::string directory;
  std::vector<std::string>
      overrides;  // run.iterations, run.threads, run.lanes, run.checkpoint_every, run.save_batches
  bool quiet = false;
};

struct EvalOptions {
  std::string source;  // run directory or checkpoint file
  std::int64_t episodes = 100;
  std::optional<std::uint64_t> seed;      // default: the run's seed
  std::string trace;                      // CSV of every step, or empty
  bool stochastic = false;                // sample actions (action-based) or controller parameters
  std::string render;                     // one episode as SVG (animated) or PNG, or empty
  std::optional<std::int64_t> episode;    // the episode --render draws (default 0)
  std::optional<std::int64_t> frame;      // a still of this recorded step (negative: from the end)
  std::optional<std::int64_t> filmstrip;  // this many stills side by side
};

struct SweepOptions {
  std::string manifest;
  std::int64_t seeds = 0;
  std::int64_t jobs = 0;  // 0: as many as cores
  std::string out;
  std::vector<std::string> overrides;
  bool quiet = false;
};

struct StudyOptions {
  std::string file;                               // the study file (.toml)
  std::string out;                                // the study directory
  std::int64_t jobs = 0;                          // runs at once; 0: one per core
  std::optional<std::int64_t> seeds, iterations;  // for every curve, instead of the file's
  std::vector<std::string> overrides;             // --set for every run, after the file's
  std::vector<std::string> figures;               // only these (empty: all)
  bool png = true;
  std::string status;  // --status DIR: report on the study in DIR instead of running one
};

struct PlotOptions {
  std::vector<std::string> inputs;  // run or sweep directories
  std::string out;                  // .svg
  std::string x = "trajectories";   // trajectories, iterations, timesteps
  std::string y = "return_mean";    // a progress.csv column (run directories)
  std::vector<std::string> labels;  // legend entries (default: directory names)
  std::string title;
  bool png = true;  // also FILE.png when a converter exists
};

struct CheckPluginOptions {
  std::string library;              // a path to pois-NAME.so, or NAME on the plugin search path
  std::string component;            // empty: every component and algorithm of the library
  std::vector<std::string> params;  // NAME=VALUE for the selected component
  std::int64_t steps = 100;         // environment episodes end after this many steps
  std::int64_t lanes = 3;           // lanes of the lane-independence check
  std::uint64_t seed = 1;
  std::string manifest;  // the experiment algorithms are checked in; empty: a small default
};

// Prints an exception that stopped a command before it ran and returns the exit code:
// bad input (InputError) 2, anything else 1.
int report_error(std::exception_ptr error);

int run_command(const RunOptions& options);
int resume_command(const ResumeOptions& options);
int validate_command(const std::string& manifest, const std::vector<std::string>& overrides);
int plugins_command(bool verbose, const std::vector<std::string>& paths);
// Markdown tables of every algorithm's and component's parameters (docs/components.md).
int reference_command(const std::vector<std::string>& paths);
int eval_command(const EvalOptions& options);
int sweep_command(const SweepOptions& options);
int plot_command(const PlotOptions& options);
int study_command(const StudyOptions& options);
// `pois study --status DIR`: the progress of the study in DIR, read without touching it.
int study_status(const StudyOptions& options);
// `pois plot STUDY_DIR -o FIGURE_DIR`: every figure of a finished study.
int plot_study(const std::filesystem::path& study, const std::filesystem::path& figures, bool png);
// Exit 0 when every check passes, 1 when one fails, 2 for a bad library, flag or component.
int check_plugin_command(const CheckPluginOptions& options);

}  // namespace pois::app
