pois_add_plugin(NAME testkit SOURCES testkit/testkit.cpp NO_INSTALL)
set_target_properties(pois-plugin-testkit PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}")

add_library(pois-test-foreign MODULE testkit/foreign.cpp)
target_link_libraries(pois-test-foreign PRIVATE Boost::headers)
set_target_properties(pois-test-foreign PROPERTIES PREFIX "" OUTPUT_NAME "pois-foreign"
  LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}")

add_library(pois-test-other-abi MODULE testkit/other_abi.cpp)
target_link_libraries(pois-test-other-abi PRIVATE pois::sdk)
set_target_properties(pois-test-other-abi PROPERTIES PREFIX "" OUTPUT_NAME "pois-otherabi"
  LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}")


# The testkit built with other code-generation flags: Eigen without vectorisation, so
# another vector width and alignment. The host must refuse it by its ABI tag.
pois_add_plugin(NAME otherflags SOURCES testkit/testkit.cpp NO_INSTALL)
target_compile_definitions(pois-plugin-otherflags PRIVATE EIGEN_DONT_VECTORIZE)
set_target_properties(pois-plugin-otherflags PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}")

pois_add_test(NAME registry_tests SOURCES plugin_library_test.cpp LINK pois_framework)
target_compile_definitions(registry_tests PRIVATE POIS_TEST_PLUGIN_DIR="${POIS_TEST_PLUGIN_DIR}")
add_dependencies(registry_tests pois-plugin-testkit pois-plugin-otherflags pois-test-foreign pois-test-other-abi)
