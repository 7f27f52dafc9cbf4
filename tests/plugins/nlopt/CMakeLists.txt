pois_add_test(NAME nlopt_optimizer_test SOURCES nlopt_optimizer_test.cpp LINK pois_nlopt_components)

pois_add_test(NAME nlopt_plugin_test SOURCES nlopt_plugin_test.cpp LINK pois::sdk)
target_compile_definitions(nlopt_plugin_test PRIVATE POIS_NLOPT_PLUGIN_FILE="$<TARGET_FILE:pois-plugin-nlopt>")
add_dependencies(nlopt_plugin_test pois-plugin-nlopt)
