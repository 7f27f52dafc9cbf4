pois_add_test(NAME gaussian_plugin_test
  SOURCES divergence_test.cpp policy_test.cpp hyperpolicy_test.cpp
  LINK pois_gaussian_components)
target_include_directories(gaussian_plugin_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/algorithms)

pois_add_test(NAME gaussian_mlp_test SOURCES mlp_test.cpp vector_tanh_test.cpp LINK pois_gaussian_components)
target_include_directories(gaussian_mlp_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/algorithms)
pois_add_test(NAME gaussian_mlp_allocation_test SOURCES mlp_allocation_test.cpp LINK pois_gaussian_components pois_test_allocation_counter)
target_include_directories(gaussian_mlp_allocation_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/algorithms)

pois_add_test(NAME gaussian_plugin_library_test SOURCES plugin_library_test.cpp LINK pois::sdk)
add_dependencies(gaussian_plugin_library_test pois-plugin-gaussian)
