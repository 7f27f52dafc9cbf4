# The host core: manifest, registry, sampler, run loop, checkpoints, distributed runs. The
# algorithms are plugins (plugins/pois, plugins/baselines); what they and the host share
# (worker pool, batch layout, the toolkit) is pois::algorithms (sdk/algorithms).
add_library(pois_framework STATIC)
target_include_directories(pois_framework PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pois_framework
  PUBLIC pois::sdk pois::algorithms tomlplusplus::tomlplusplus Threads::Threads
  PRIVATE pois_warnings)
target_compile_definitions(pois_framework PRIVATE
  POIS_BUILD_PLUGIN_DIR="${POIS_PLUGIN_BUILD_DIR}"
  POIS_BUILD_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  POIS_PLUGIN_INSTALL_SUBDIR="${POIS_PLUGIN_INSTALL_DIR}")

# One folder per module; each adds its sources with target_sources(pois_framework ...),
# except conformance/, its own library (pois_conformance) for `pois check-plugin`.
foreach(module core manifest registry distributed sampling checkpoint run campaign conformance)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
