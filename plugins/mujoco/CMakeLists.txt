# MuJoCo tasks on Debian's libmujoco-dev 2.2: swimmer and inverted-double-pendulum (rllab,
# the POIS paper), hopper, half-cheetah, walker2d, ant (gym v4), and model (any MJCF file).
# The MJCF files in models/ are installed beside the plugin, in lib/pois/mujoco/.
#
# Debian's mujocoConfig.cmake names a qhull include folder that the package does not
# install, which CMake refuses; the header and library are found directly instead.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(pois_mujoco_library INTERFACE)
target_include_directories(pois_mujoco_library SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(pois_mujoco_library INTERFACE ${MUJOCO_LIBRARY} ${CMAKE_DL_LIBS})

set(POIS_MUJOCO_MODELS
  models/swimmer.xml
  models/inverted_double_pendulum.xml
  models/hopper.xml
  models/half_cheetah.xml
  models/walker2d.xml
  models/ant.xml)

add_library(pois_mujoco_components STATIC
  model_file.cpp
  swimmer.cpp
  inverted_double_pendulum.cpp
  locomotion.cpp
  mjcf_model.cpp
  svg_render.cpp)
target_include_directories(pois_mujoco_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pois_mujoco_components PUBLIC pois::sdk pois_mujoco_library PRIVATE pois_warnings)

pois_add_plugin(NAME mujoco SOURCES register.cpp LINK pois_mujoco_components)

# pois_mujoco_copy_models(<target> <directory>): the shipped models in <directory>/mujoco/,
# where code linked into <target> looks for them (beside the library or executable).
function(pois_mujoco_copy_models target directory)
  file(GLOB models "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/models/*.xml")
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E make_directory ${directory}/mujoco
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${models} ${directory}/mujoco/)
endfunction()
pois_mujoco_copy_models(pois-plugin-mujoco "${POIS_PLUGIN_BUILD_DIR}")
install(FILES ${POIS_MUJOCO_MODELS} DESTINATION "${POIS_PLUGIN_INSTALL_DIR}/mujoco")

# Writes an SVG of each task's model at its reset state (docs/images/).
add_executable(pois-mujoco-render render_tool.cpp)
target_link_libraries(pois-mujoco-render PRIVATE pois_mujoco_components pois_warnings)
pois_mujoco_copy_models(pois-mujoco-render "$<TARGET_FILE_DIR:pois-mujoco-render>")
