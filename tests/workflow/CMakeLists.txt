# The experiment workflow: checkpoints, resume, signals, eval, sweep, plot, and the run
# directory under faults (locks, damaged files, a full disk).
pois_add_test(NAME workflow_tests
  SOURCES checkpoint_test.cpp run_directory_test.cpp workflow_test.cpp hardening_test.cpp study_test.cpp campaign_test.cpp
    batch_files_test.cpp run_files_test.cpp figure_test.cpp
  LINK pois_framework)
target_compile_definitions(workflow_tests PRIVATE
  POIS_EXECUTABLE="$<TARGET_FILE:pois>"
  POIS_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests"
  POIS_WORKFLOW_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  POIS_STUDY_DIR="${PROJECT_SOURCE_DIR}/apps/studies")
add_dependencies(workflow_tests pois pois-plugin-analytic pois-plugin-gaussian pois-plugin-linesearch
  pois-plugin-box2d pois-plugin-critics pois-plugin-mujoco)
