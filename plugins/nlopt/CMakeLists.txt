# NLopt-driven offline phase. Debian ships two NLopt package configs under the same name
# (cmake/nlopt: target NLopt::nlopt; cmake/nlopt_cxx: NLopt::nlopt_cxx, from
# libnlopt-cxx-dev, which also installs nlopt.hpp). nlopt.hpp is an inline wrapper over the
# C API, so either library serves; the header must exist.
find_package(NLopt 2.7 REQUIRED CONFIG)
if(TARGET NLopt::nlopt_cxx)
  set(POIS_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  set(POIS_NLOPT_TARGET NLopt::nlopt)
endif()
find_path(POIS_NLOPT_CXX_INCLUDE_DIR nlopt.hpp HINTS ${NLOPT_INCLUDE_DIRS})
if(NOT POIS_NLOPT_CXX_INCLUDE_DIR)
  message(FATAL_ERROR "nlopt.hpp not found: install the NLopt C++ header (Debian: libnlopt-cxx-dev)")
endif()

add_library(pois_nlopt_components STATIC nlopt_optimizer.cpp)
target_include_directories(pois_nlopt_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${POIS_NLOPT_CXX_INCLUDE_DIR})
target_link_libraries(pois_nlopt_components PUBLIC pois::sdk ${POIS_NLOPT_TARGET} PRIVATE pois_warnings)

pois_add_plugin(NAME nlopt SOURCES register.cpp LINK pois_nlopt_components)
