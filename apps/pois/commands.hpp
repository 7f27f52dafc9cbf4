// The subcommands of `pois`. Each returns the process exit code: 0 success, 2 bad input,
// 1 failure while running.
#pragma once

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

int run_command(const RunOptions& options);
int validate_command(const std::string& manifest, const std::vector<std::string>& overrides);
int plugins_command(bool verbose, const std::vector<std::string>& paths);
// Markdown tables of every algorithm's and component's parameters (docs/components.md).
int reference_command(const std::vector<std::string>& paths);

}  // namespace pois::app
