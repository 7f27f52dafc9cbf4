cmake_minimum_required(VERSION 3.25)
project(pois VERSION 0.1.0 DESCRIPTION "Policy Optimization via Importance Sampling" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(POIS_WERROR "Treat warnings as errors" OFF)
option(POIS_BUILD_TESTS "Build the test suite" ON)
option(POIS_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(POIS_NATIVE "Build for this machine's instruction set (-march=native); OFF for a portable build" ON)

# Code-generation flags of every target in the tree; exported with the package so that
# pois_add_plugin() gives out-of-tree plugins the same ones. -march changes Eigen's vector
# width and alignment, which the ABI tag records (sdk/include/pois/version.hpp), so a
# plugin built with other flags is refused. -ffp-contract=off: g++ fuses a*b+c into an FMA
# by default (even with -std=c++20) wherever the target has FMA; off, scalar code rounds as
# written whatever -march says, and only explicit FMA (Eigen's packet products, the MLP
# kernel) uses it. No -ffast-math: results stay reproducible for a given build.
set(POIS_CODEGEN_FLAGS -ffp-contract=off)
if(POIS_NATIVE)
  list(PREPEND POIS_CODEGEN_FLAGS -march=native)
endif()
add_compile_options(${POIS_CODEGEN_FLAGS})

include(GNUInstallDirs)
# Fixed (not CMAKE_INSTALL_LIBDIR) so the app finds plugins at <prefix>/lib/pois on every layout.
set(POIS_PLUGIN_INSTALL_DIR "lib/pois")
set(POIS_PLUGIN_BUILD_DIR "${PROJECT_BINARY_DIR}/lib/pois")
# Installed programs and plugins find libpois-algorithms.so (the algorithm toolkit)
# relative to themselves, wherever the prefix is.
file(RELATIVE_PATH POIS_BIN_TO_LIB "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
file(RELATIVE_PATH POIS_PLUGIN_TO_LIB "/${POIS_PLUGIN_INSTALL_DIR}" "/${CMAKE_INSTALL_LIBDIR}")
set(POIS_PROGRAM_RPATH "$ORIGIN/${POIS_BIN_TO_LIB}")
set(POIS_LIBRARY_RPATH "$ORIGIN/${POIS_PLUGIN_TO_LIB}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Warnings for our own targets only (never exported to plugin authors).
add_library(pois_warnings INTERFACE)
target_compile_options(pois_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${POIS_WERROR}>:-Werror>)
# g++ 12 reports the deliberately undefined operand of its own AVX-512 intrinsics
# (_mm512_undefined_pd) as uninitialised wherever Eigen's AVX-512 code inlines (GCC bug
# 105593, fixed in g++ 13). The portable build keeps both warnings.
if(POIS_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(pois_warnings INTERFACE -Wno-uninitialized -Wno-maybe-uninitialized)
endif()

# Adds every immediate subfolder of the current source folder that has a CMakeLists.txt,
# so a new plugin or test folder needs no edit elsewhere.
function(pois_add_subdirectories)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()

add_subdirectory(sdk)
include(sdk/cmake/PoisPlugin.cmake)
set(POIS_ABI_SOURCE "${PROJECT_SOURCE_DIR}/sdk/src/abi_tag.cpp")

add_subdirectory(framework)
add_subdirectory(plugins)
add_subdirectory(apps)
# The documentation (and its pictures) the README sends readers to, for an installed pois.
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pois/docs)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/pois)

if(POIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
