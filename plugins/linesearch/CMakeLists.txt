# Step rules: parabolic line search (default), fixed step, Adam.
add_library(pois_linesearch_components STATIC
  parabolic_line_search.cpp
  fixed_step.cpp
  adam_step.cpp)
target_include_directories(pois_linesearch_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pois_linesearch_components PUBLIC pois::sdk PRIVATE pois_warnings)

pois_add_plugin(NAME linesearch SOURCES register.cpp LINK pois_linesearch_components)
