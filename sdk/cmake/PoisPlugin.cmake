# pois_add_plugin(NAME <name> SOURCES <src>... [LINK <target>...] [NO_INSTALL])
#
# Builds the plugin library `pois-<name>.so`, which a manifest names as plugin = "<name>".
# Used in the pois tree and, from the installed package, by out-of-tree projects.
# The plugin gets pois's code-generation flags (POIS_CODEGEN_FLAGS, e.g. -march=native:
# they change Eigen's memory layout, which the host checks through the ABI tag) and, when
# the project sets no build type, Release optimisation.
function(pois_add_plugin)
  cmake_parse_arguments(ARG "NO_INSTALL" "NAME" "SOURCES;LINK" ${ARGN})
  if(NOT ARG_NAME)
    message(FATAL_ERROR "pois_add_plugin: NAME is required")
  endif()
  if(NOT ARG_NAME MATCHES "^[a-z][a-z0-9-]*$")
    message(FATAL_ERROR "pois_add_plugin: NAME '${ARG_NAME}' must be lowercase letters, digits and '-'")
  endif()
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "pois_add_plugin: SOURCES are required")
  endif()
  set(target pois-plugin-${ARG_NAME})
  add_library(${target} MODULE ${ARG_SOURCES} ${POIS_ABI_SOURCE})
  target_link_libraries(${target} PRIVATE pois::sdk ${ARG_LINK})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME "pois-${ARG_NAME}"
    CXX_STANDARD 20
    CXX_STANDARD_REQUIRED ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_compile_options(${target} PRIVATE ${POIS_CODEGEN_FLAGS})
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    separate_arguments(release_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS_RELEASE}")
    target_compile_options(${target} PRIVATE ${release_flags})
  endif()
  # A plugin that links pois::algorithms finds libpois-algorithms.so where pois installed
  # it (the host has it loaded already; this serves tools that load a plugin alone).
  if(DEFINED POIS_LIBRARY_RPATH)
    set_target_properties(${target} PROPERTIES INSTALL_RPATH "${POIS_LIBRARY_RPATH}")
  endif()
  # Missing symbols fail at link time, not when a user's run loads the plugin.
  target_link_options(${target} PRIVATE "LINKER:--no-undefined")
  if(DEFINED POIS_PLUGIN_BUILD_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${POIS_PLUGIN_BUILD_DIR}")
  endif()
  if(TARGET pois_warnings)
    target_link_libraries(${target} PRIVATE pois_warnings)
  endif()
  # Lets the tree depend on every plugin (e.g. the generated component reference).
  set_property(GLOBAL APPEND PROPERTY POIS_PLUGIN_TARGETS ${target})
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION "${POIS_PLUGIN_INSTALL_DIR}")
  endif()
endfunction()
