# Value functions (critics) for the baselines: rllab's linear-feature baseline and an MLP.
add_library(pois_critics_components STATIC
  value_function_checks.cpp
  ridge_regression.cpp
  linear_feature_baseline.cpp
  running_moments.cpp
  mlp_value_function.cpp)
target_include_directories(pois_critics_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The MLP critic uses the gaussian plugin's network (forward, backward, column-stable sums).
target_link_libraries(pois_critics_components PUBLIC pois::sdk pois_gaussian_components PRIVATE pois_warnings)

pois_add_plugin(NAME critics SOURCES register.cpp LINK pois_critics_components)
