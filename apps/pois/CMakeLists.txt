# The host app. The default experiment is the ready-made classic cart-pole P-POIS
# manifest, embedded at build time so `pois run` works with no file at all.
set(POIS_DEFAULT_MANIFEST "${PROJECT_SOURCE_DIR}/apps/manifests/cartpole-classic-ppois.toml")
file(READ "${POIS_DEFAULT_MANIFEST}" POIS_DEFAULT_MANIFEST_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${POIS_DEFAULT_MANIFEST}")
configure_file(default_manifest.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/default_manifest.hpp" @ONLY)

# The app's code, shared by pois and pois-mpi (compiled once).
add_library(pois_app_core OBJECT exit_status.cpp run_command.cpp plugins_command.cpp console_progress.cpp
  stop_signals.cpp eval_command.cpp episode_animation.cpp sweep_command.cpp plot_command.cpp
  csv_table.cpp learning_curve_figure.cpp study_file.cpp study_command.cpp command_flags.cpp
  figure_file.cpp)
target_include_directories(pois_app_core PUBLIC "${CMAKE_CURRENT_BINARY_DIR}/generated" ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pois_app_core PUBLIC pois_framework CLI11::CLI11 Boost::headers PRIVATE pois_warnings)

add_executable(pois main.cpp check_plugin_command.cpp
  $<TARGET_OBJECTS:pois_allocation_hook>)
target_link_libraries(pois PRIVATE pois_app_core pois_conformance pois_warnings ${CMAKE_DL_LIBS})
# check-plugin counts allocations with the hook's malloc family: export it explicitly, so
# that plugins bind to it whatever the executable otherwise exports.
target_link_options(pois PRIVATE "LINKER:--export-dynamic-symbol=malloc,--export-dynamic-symbol=calloc"
  "LINKER:--export-dynamic-symbol=realloc,--export-dynamic-symbol=free,--export-dynamic-symbol=memalign"
  "LINKER:--export-dynamic-symbol=aligned_alloc,--export-dynamic-symbol=posix_memalign")
# The build-tree binary sits in bin/ beside lib/pois/, like the installed one.
set_target_properties(pois PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin"
  INSTALL_RPATH "${POIS_PROGRAM_RPATH}")
install(TARGETS pois RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# pois-mpi: the same app code (pois_app_core) with an MPI main, linked with the MPI
# communicator; built when MPI is found (framework/distributed/mpi). It has no check-plugin
# (and so no malloc hook): conformance checks are a single-process matter.
if(TARGET pois_mpi)
  add_executable(pois-mpi mpi_main.cpp mpi_commands.cpp)
  target_link_libraries(pois-mpi PRIVATE pois_app_core pois_mpi pois_warnings)
  set_target_properties(pois-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin"
    INSTALL_RPATH "${POIS_PROGRAM_RPATH}")
  install(TARGETS pois-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
