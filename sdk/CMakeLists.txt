# The SDK: public headers, the ABI-tag source every plugin compiles, and the CMake
# package that lets an out-of-tree project call pois_add_plugin().
add_library(pois_sdk INTERFACE)
add_library(pois::sdk ALIAS pois_sdk)
set_target_properties(pois_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(pois_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pois_sdk INTERFACE cxx_std_20)
# Identical in every translation unit of host and plugins (engineering notes).
target_compile_definitions(pois_sdk INTERFACE BOOST_DLL_USE_STD_FS)
target_link_libraries(pois_sdk INTERFACE Eigen3::Eigen Boost::headers ${CMAKE_DL_LIBS})

add_subdirectory(algorithms)

include(CMakePackageConfigHelpers)
set(POIS_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/pois")

install(TARGETS pois_sdk EXPORT poisTargets)
install(DIRECTORY include/pois DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES src/abi_tag.cpp DESTINATION ${CMAKE_INSTALL_DATADIR}/pois)
# The example plugin projects (docs/writing-plugins.md), each buildable against the installed
# package on its own; a build directory made inside one is not shipped.
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pois/examples REGEX "/build[^/]*$" EXCLUDE)
install(EXPORT poisTargets NAMESPACE pois:: DESTINATION ${POIS_CMAKE_INSTALL_DIR})
configure_package_config_file(cmake/poisConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/poisConfig.cmake"
  INSTALL_DESTINATION ${POIS_CMAKE_INSTALL_DIR}
  PATH_VARS CMAKE_INSTALL_DATADIR CMAKE_INSTALL_LIBDIR POIS_PLUGIN_INSTALL_DIR)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/poisConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/poisConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/poisConfigVersion.cmake"
  cmake/PoisPlugin.cmake
  DESTINATION ${POIS_CMAKE_INSTALL_DIR})
