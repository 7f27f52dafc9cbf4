# The SDK examples (sdk/examples/*) built in the tree as well, with the tree's warnings
# (-Werror), and checked: gradients against finite differences, lanes independent, step
# rules and optimizers never worse than where they start; the algorithm (cross-entropy) by
# `pois check-plugin` (tests/check_plugin). The install test builds and
# runs the same sources against an installed pois.
set(example_dir "${PROJECT_SOURCE_DIR}/sdk/examples")
set(example_plugins "")
foreach(example armijo-step tanh-policy rbf-controller full-gaussian projected-adam time-baseline cross-entropy)
  string(REPLACE "-" "_" source ${example})
  set(link "")
  if(example STREQUAL "cross-entropy")
    set(link pois::algorithms)  # an algorithm: its CMakeLists.txt links the toolkit too
  endif()
  pois_add_plugin(NAME example-${example} SOURCES "${example_dir}/${example}/${source}.cpp" NO_INSTALL
    LINK ${link})
  set_target_properties(pois-plugin-example-${example} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}/examples")
  list(APPEND example_plugins pois-plugin-example-${example})
endforeach()

pois_add_test(NAME examples_test SOURCES examples_test.cpp LINK pois_framework)
target_compile_definitions(examples_test PRIVATE POIS_EXAMPLE_PLUGIN_DIR="${POIS_TEST_PLUGIN_DIR}/examples")
add_dependencies(examples_test ${example_plugins} pois-plugin-gaussian)
