# Performance baselines. The hand-written P-POIS (handwritten_ppois.hpp) is a header
# benchmarks include to time it in the same run as the framework; its unit test needs no
# Google Benchmark and is built with the test suite.
pois_add_test(NAME handwritten_ppois_test SOURCES handwritten_ppois_test.cpp LINK pois::sdk)

if(POIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(baseline_benchmark baseline_benchmark.cpp)
  target_link_libraries(baseline_benchmark PRIVATE benchmark::benchmark pois::sdk pois_warnings)
endif()

if(POIS_BUILD_BENCHMARKS)
  # main() of the benchmarks that load plugins: the build's plugins unless POIS_PLUGIN_PATH is set.
  add_library(pois_plugin_benchmark_main OBJECT plugin_benchmark_main.cpp)
  target_link_libraries(pois_plugin_benchmark_main PRIVATE benchmark::benchmark pois_warnings)
  target_compile_definitions(pois_plugin_benchmark_main PRIVATE POIS_PLUGIN_BUILD_DIR="${POIS_PLUGIN_BUILD_DIR}")
endif()

if(POIS_BUILD_BENCHMARKS)
  # The framework's P-POIS through plugins against the hand-written one (docs/performance.md).
  add_executable(ppois_overhead_benchmark ppois_overhead_benchmark.cpp)
  target_link_libraries(ppois_overhead_benchmark PRIVATE pois_plugin_benchmark_main benchmark::benchmark pois_framework
    pois_warnings)
  target_compile_definitions(ppois_overhead_benchmark PRIVATE POIS_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests")
  add_dependencies(ppois_overhead_benchmark pois-plugin-analytic pois-plugin-gaussian pois-plugin-linesearch)
endif()

# Box2D tasks end to end: a plugin step against raw Box2D, and sampling thread scaling
# (docs/performance.md, "Box2D tasks").
if(POIS_BUILD_BENCHMARKS)
  find_package(box2d REQUIRED)
  add_executable(box2d_plugin_step_benchmark box2d_plugin_step_benchmark.cpp)
  target_link_libraries(box2d_plugin_step_benchmark PRIVATE pois_plugin_benchmark_main benchmark::benchmark
    pois_framework box2d::box2d pois_warnings)
  add_dependencies(box2d_plugin_step_benchmark pois-plugin-box2d)
  add_executable(box2d_sampling_benchmark box2d_sampling_benchmark.cpp)
  target_link_libraries(box2d_sampling_benchmark PRIVATE pois_plugin_benchmark_main benchmark::benchmark
    pois_framework pois_warnings)
  target_compile_definitions(box2d_sampling_benchmark PRIVATE
    POIS_PAPER_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests/paper")
  add_dependencies(box2d_sampling_benchmark pois-plugin-box2d pois-plugin-gaussian pois-plugin-linesearch)
endif()

# Deep policies (docs/performance.md, "Deep policies").
if(POIS_BUILD_BENCHMARKS)
  add_executable(deep_benchmark deep_benchmark.cpp)
  target_link_libraries(deep_benchmark PRIVATE pois_plugin_benchmark_main benchmark::benchmark pois_framework
    pois_gaussian_components pois_warnings)
  add_dependencies(deep_benchmark pois-plugin-gaussian pois-plugin-box2d pois-plugin-linesearch)
  target_compile_definitions(deep_benchmark PRIVATE
    POIS_DEEP_APOIS_MANIFEST="${PROJECT_SOURCE_DIR}/apps/manifests/paper/cartpole-apois-deep.toml")
endif()

# The critics' fit and predict cost on one N = 100, H = 500 batch (no baseline to compare:
# it measures what a baseline algorithm pays per iteration for its value function).
if(POIS_BUILD_BENCHMARKS)
  add_executable(critics_benchmark critics_benchmark.cpp)
  target_link_libraries(critics_benchmark PRIVATE benchmark::benchmark pois_framework pois_critics_components
    pois_warnings)
endif()

# MuJoCo tasks end to end: a Swimmer plugin step against a raw mj_step loop, every task's
# step cost, and Swimmer sampling thread scaling (docs/performance.md, "MuJoCo tasks").
if(POIS_BUILD_BENCHMARKS AND TARGET pois-plugin-mujoco)
  add_executable(mujoco_plugin_step_benchmark mujoco_plugin_step_benchmark.cpp)
  target_link_libraries(mujoco_plugin_step_benchmark PRIVATE pois_plugin_benchmark_main benchmark::benchmark
    pois_framework pois_mujoco_library pois_warnings)
  add_dependencies(mujoco_plugin_step_benchmark pois-plugin-mujoco)
  add_executable(mujoco_sampling_benchmark mujoco_sampling_benchmark.cpp)
  target_link_libraries(mujoco_sampling_benchmark PRIVATE pois_plugin_benchmark_main benchmark::benchmark
    pois_framework pois_warnings)
  target_compile_definitions(mujoco_sampling_benchmark PRIVATE
    POIS_PAPER_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests/paper")
  add_dependencies(mujoco_sampling_benchmark pois-plugin-mujoco pois-plugin-gaussian pois-plugin-linesearch)
endif()
