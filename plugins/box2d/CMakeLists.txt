# Box2D tasks (rllab's box2d environments): cartpole, inverted-pendulum, mountain-car,
# acrobot, double-inverted-pendulum; plus pois-box2d-render, which draws a task's world.
find_package(box2d REQUIRED)

add_library(pois_box2d_components STATIC
  world_building.cpp
  world_memory.cpp
  cart_pole_world.cpp
  cartpole.cpp
  inverted_pendulum.cpp
  mountain_car.cpp
  acrobot.cpp
  double_inverted_pendulum.cpp
  svg_render.cpp)
target_include_directories(pois_box2d_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pois_box2d_components PUBLIC pois::sdk box2d::box2d PRIVATE pois_warnings)

pois_add_plugin(NAME box2d SOURCES register.cpp LINK pois_box2d_components)

# Writes an SVG of each task's world in its nominal initial state (docs/images/).
add_executable(pois-box2d-render render_tool.cpp)
target_link_libraries(pois-box2d-render PRIVATE pois_box2d_components pois_warnings)
