// Progress of a run on the console: one line per iteration and a final summary.
#pragma once

#include <cstdio>

#include "run/run_loop.hpp"

namespace pois::app {

class ConsoleProgress final : public RunObserver {
 public:
  explicit ConsoleProgress(std::FILE* out) : out_(out) {}
  void on_start(const Experiment& experiment) override;
  void on_iteration(const IterationRecord& record) override;

 private:
  std::FILE* out_;
};

}  // namespace pois::app
