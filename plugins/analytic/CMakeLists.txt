# Analytic tasks: closed-form or ODE dynamics with no physics engine.
add_library(pois_analytic_components STATIC
  lqg_closed_form.cpp
  lqg.cpp
  cartpole_classic.cpp
  mountain_car_continuous.cpp
  acrobot.cpp)
target_include_directories(pois_analytic_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pois_analytic_components PUBLIC pois::sdk PRIVATE pois_warnings)

pois_add_plugin(NAME analytic SOURCES register.cpp LINK pois_analytic_components)
