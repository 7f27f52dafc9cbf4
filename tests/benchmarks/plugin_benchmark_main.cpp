// main() of the benchmarks that load the build's plugins. Outside ctest nothing sets
// POIS_PLUGIN_PATH, so it points at the build's plugin directory unless already set.
#include <benchmark/benchmark.h>

#include <cstdlib>

int main(int argc, char** argv) {
  ::setenv("POIS_PLUGIN_PATH", POIS_PLUGIN_BUILD_DIR, 0);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
