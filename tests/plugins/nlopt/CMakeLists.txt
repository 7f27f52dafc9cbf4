pois_add_test(NAME nlopt_optimizer_test SOURCES nlopt_optimizer_test.cpp LINK pois_nlopt_components)

pois_add_test(NAME nlopt_plugin_test SOURCES nlopt_plugin_test.cpp LINK pois::sdk)
target_compile_definitions(nlopt_plugin_test PRIVATE POIS_NLOPT_PLUGIN_FILE="$<TARGET_FILE:pois-plugin-nlopt>")
add_dependencies(nlopt_plugin_test pois-plugin-nlopt)

# The real P-POIS offline problem, from the hand-written baseline's batch and bound.
pois_add_test(NAME nlopt_ppois_test SOURCES nlopt_ppois_test.cpp LINK pois_nlopt_components)
target_include_directories(nlopt_ppois_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/benchmarks)
