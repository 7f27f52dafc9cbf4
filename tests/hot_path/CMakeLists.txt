pois_add_test(NAME hot_path_tests SOURCES sampler_allocation_test.cpp LINK pois_framework pois_test_allocation_counter)
# Exported, so the plugins' calls to malloc resolve to the counting one of the test.
set_target_properties(hot_path_tests PROPERTIES ENABLE_EXPORTS ON)
add_dependencies(hot_path_tests pois-plugin-analytic pois-plugin-gaussian pois-plugin-linesearch)
