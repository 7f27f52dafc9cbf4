pois_add_test(NAME analytic_tests
  SOURCES
    cartpole_classic_test.cpp
    mountain_car_continuous_test.cpp
    acrobot_test.cpp
    lqg_test.cpp
    task_common_test.cpp
  LINK pois_analytic_components)

# ns per cart-pole step, the framework's performance reference. Run by hand:
#   build/tests/plugins/analytic/analytic_benchmark
if(POIS_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(analytic_benchmark cartpole_classic_benchmark.cpp)
    target_link_libraries(analytic_benchmark PRIVATE pois_analytic_components benchmark::benchmark pois_warnings)
  else()
    message(STATUS "Google Benchmark not found: analytic_benchmark not built")
  endif()
endif()
