# Performance baselines. The hand-written P-POIS (handwritten_ppois.hpp) is a header
# benchmarks include to time it in the same run as the framework; its unit test needs no
# Google Benchmark and is built with the test suite.
pois_add_test(NAME handwritten_ppois_test SOURCES handwritten_ppois_test.cpp LINK pois::sdk)

if(POIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(baseline_benchmark baseline_benchmark.cpp)
  target_link_libraries(baseline_benchmark PRIVATE benchmark::benchmark pois::sdk pois_warnings)
endif()

# Deep policies (docs/performance.md, "Deep policies").
if(POIS_BUILD_BENCHMARKS)
  add_executable(deep_benchmark deep_benchmark.cpp)
  target_link_libraries(deep_benchmark PRIVATE benchmark::benchmark pois_framework pois_gaussian_components
    pois_warnings)
  add_dependencies(deep_benchmark pois-plugin-gaussian pois-plugin-box2d pois-plugin-linesearch)
endif()
