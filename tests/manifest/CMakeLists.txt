pois_add_test(NAME manifest_tests SOURCES manifest_test.cpp numbers_test.cpp LINK pois_framework)
target_compile_definitions(manifest_tests PRIVATE POIS_TEST_PLUGIN_DIR="${POIS_TEST_PLUGIN_DIR}")
add_dependencies(manifest_tests pois-plugin-testkit pois-test-foreign pois-test-other-abi
  pois-plugin-gaussian pois-plugin-linesearch)
