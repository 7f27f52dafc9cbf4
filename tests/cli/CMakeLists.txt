pois_add_test(NAME cli_tests SOURCES cli_test.cpp)
target_compile_definitions(cli_tests PRIVATE
  POIS_EXECUTABLE="$<TARGET_FILE:pois>"
  POIS_TEST_PLUGIN_DIR="${POIS_TEST_PLUGIN_DIR}"
  POIS_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests")
add_dependencies(cli_tests pois pois-plugin-testkit pois-test-foreign pois-test-other-abi pois-test-previous-abi
  pois-plugin-gaussian pois-plugin-linesearch pois-plugin-critics)
