pois_add_test(NAME gaussian_plugin_test
  SOURCES divergence_test.cpp policy_test.cpp hyperpolicy_test.cpp
  LINK pois_gaussian_components)
target_include_directories(gaussian_plugin_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/algorithms)
