# Conformance checks of plugin components and algorithms (`pois check-plugin`): a library
# the app calls.
add_library(pois_conformance STATIC
  check_component.cpp algorithm_checks.cpp construction_checks.cpp environment_checks.cpp policy_checks.cpp
  distribution_checks.cpp value_function_checks.cpp offline_checks.cpp quadratic_surrogate.cpp)
target_include_directories(pois_conformance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pois_conformance PUBLIC pois_framework PRIVATE pois_warnings)

# The malloc family, counting while a check measures. Linked into an executable only: its
# definitions must be the executable's own, so that they interpose every library's.
add_library(pois_allocation_hook OBJECT allocation_hook.cpp)
target_include_directories(pois_allocation_hook PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pois_allocation_hook PRIVATE pois::sdk pois_warnings)
