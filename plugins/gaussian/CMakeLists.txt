# The diagonal-gaussian family: action policy, controller, hyperpolicy, divergences.
add_library(pois_gaussian_components STATIC
  linear_policy.cpp
  linear_controller.cpp
  mlp.cpp
  mlp_policy.cpp
  mlp_controller.cpp
  diagonal_gaussian.cpp
  renyi_divergence.cpp
  kl_divergence.cpp)
target_include_directories(pois_gaussian_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pois_gaussian_components PUBLIC pois::sdk PRIVATE pois_warnings)

pois_add_plugin(NAME gaussian SOURCES register.cpp LINK pois_gaussian_components)
