pois_add_test(NAME box2d_tasks_test
  SOURCES physics_test.cpp rewards_test.cpp determinism_test.cpp params_test.cpp
  LINK pois_box2d_components)

# Own executable: it replaces malloc to count allocations made by step().
pois_add_test(NAME box2d_allocation_test SOURCES allocation_test.cpp LINK pois_box2d_components pois_test_allocation_counter)

if(POIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(box2d_step_benchmark step_benchmark.cpp)
  target_link_libraries(box2d_step_benchmark PRIVATE pois_box2d_components benchmark::benchmark pois_warnings)
endif()

# Loads the built plugin library as the host does.
pois_add_test(NAME box2d_plugin_test SOURCES plugin_load_test.cpp LINK pois_box2d_components)
add_dependencies(box2d_plugin_test pois-plugin-box2d)
target_compile_definitions(box2d_plugin_test PRIVATE POIS_BOX2D_PLUGIN_FILE="$<TARGET_FILE:pois-plugin-box2d>")
