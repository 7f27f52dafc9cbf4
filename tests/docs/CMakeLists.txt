pois_add_test(NAME docs_tests SOURCES component_reference_test.cpp)
target_compile_definitions(docs_tests PRIVATE
  POIS_EXECUTABLE="$<TARGET_FILE:pois>"
  POIS_COMPONENT_REFERENCE="${PROJECT_SOURCE_DIR}/docs/components.md")
# Every plugin of the tree, so the reference lists them all.
get_property(pois_plugin_targets GLOBAL PROPERTY POIS_PLUGIN_TARGETS)
add_dependencies(docs_tests pois ${pois_plugin_targets})
# Relative links and images of README.md and docs/ point at files of the tree.
pois_add_test(NAME docs_links_test SOURCES links_test.cpp)
target_compile_definitions(docs_links_test PRIVATE POIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
