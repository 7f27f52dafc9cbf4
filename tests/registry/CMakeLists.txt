pois_add_plugin(NAME testkit SOURCES testkit/testkit.cpp NO_INSTALL)
set_target_properties(pois-plugin-testkit PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}")
# Test algorithms, one of them named p-pois: a directory of their own, so that only the
# tests that ask for them search it.
set(POIS_TEST_ALGORITHM_DIR "${POIS_TEST_PLUGIN_DIR}/algorithms")
pois_add_plugin(NAME algokit SOURCES testkit/algorithms.cpp NO_INSTALL)
set_target_properties(pois-plugin-algokit PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_ALGORITHM_DIR}")
add_dependencies(pois-plugin-testkit pois-plugin-algokit)

# A plugin of the previous SDK ABI (every other tag field the host's), which the host
# must refuse; built with the testkit, on which every loader test depends.
add_library(pois-test-previous-abi MODULE testkit/previous_abi.cpp)
target_link_libraries(pois-test-previous-abi PRIVATE pois::sdk)
set_target_properties(pois-test-previous-abi PROPERTIES PREFIX "" OUTPUT_NAME "pois-previousabi"
  LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}")
add_dependencies(pois-plugin-testkit pois-test-previous-abi)

add_library(pois-test-foreign MODULE testkit/foreign.cpp)
target_link_libraries(pois-test-foreign PRIVATE Boost::headers)
set_target_properties(pois-test-foreign PROPERTIES PREFIX "" OUTPUT_NAME "pois-foreign"
  LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}")

# Libraries exporting an ABI tag other than the host's: <target> <file name> [<tag>].
function(pois_add_other_abi_plugin target file)
  add_library(${target} MODULE testkit/other_abi.cpp)
  target_link_libraries(${target} PRIVATE pois::sdk)
  if(ARGC GREATER 2)
    target_compile_definitions(${target} PRIVATE "POIS_TEST_ABI_TAG=\"${ARGV2}\"")
  endif()
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME "${file}"
    LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}")
endfunction()
pois_add_other_abi_plugin(pois-test-other-abi pois-otherabi)
pois_add_other_abi_plugin(pois-test-empty-abi pois-emptyabi "")
pois_add_other_abi_plugin(pois-test-malformed-abi pois-malformedabi "not-a-tag")

# The testkit built with other code-generation flags: Eigen without vectorisation, so
# another vector width and alignment. The host must refuse it by its ABI tag.
pois_add_plugin(NAME otherflags SOURCES testkit/testkit.cpp NO_INSTALL)
target_compile_definitions(pois-plugin-otherflags PRIVATE EIGEN_DONT_VECTORIZE)
set_target_properties(pois-plugin-otherflags PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}")

# Loading and listing plugins; damaged and odd plugin files (each in a child process, so a
# crash fails the test).
pois_add_test(NAME registry_tests SOURCES plugin_library_test.cpp plugin_file_test.cpp LINK pois_framework)
# Mutants of a shipped plugin, listed and loaded (about 500 child processes).
pois_add_test(NAME registry_fuzz_tests SOURCES elf_fuzz_test.cpp LINK pois_framework LABELS fuzz)
foreach(t registry_tests registry_fuzz_tests)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${t} PRIVATE POIS_TEST_PLUGIN_DIR="${POIS_TEST_PLUGIN_DIR}"
    POIS_TEST_ALGORITHM_DIR="${POIS_TEST_ALGORITHM_DIR}"
    POIS_SHIPPED_PLUGIN_FILE="$<TARGET_FILE:pois-plugin-linesearch>"
    POIS_EXECUTABLE="$<TARGET_FILE:pois>" POIS_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests"
    POIS_STRIP="${CMAKE_STRIP}")
endforeach()
add_dependencies(registry_tests pois pois-plugin-testkit pois-plugin-otherflags pois-test-foreign pois-test-other-abi pois-test-empty-abi
  pois-test-malformed-abi pois-plugin-linesearch pois-plugin-analytic pois-plugin-gaussian)
add_dependencies(registry_fuzz_tests pois-plugin-linesearch)
