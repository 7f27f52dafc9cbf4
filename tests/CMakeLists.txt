find_package(GTest REQUIRED)

# Test plugins (tests/registry/testkit) are built here, apart from the real ones.
set(POIS_TEST_PLUGIN_DIR "${CMAKE_CURRENT_BINARY_DIR}/test-plugins")
include(GoogleTest)

# pois_add_test(NAME <name> SOURCES <src>... [LINK <lib>...] [LABELS <label>])
# One GoogleTest executable; each TEST becomes a CTest test.
function(pois_add_test)
  cmake_parse_arguments(ARG "" "NAME;LABELS" "SOURCES;LINK" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE GTest::gtest GTest::gtest_main pois_warnings ${ARG_LINK})
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  gtest_discover_tests(${ARG_NAME}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${labels}" ENVIRONMENT "POIS_PLUGIN_PATH=${POIS_PLUGIN_BUILD_DIR}")
endfunction()

pois_add_subdirectories()
