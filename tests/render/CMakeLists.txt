# `pois eval --render`: the animated SVG is well-formed XML, its frames and keyTimes agree
# with the episode, every task family draws itself (a task without the hook is plotted),
# and, where Debian's chromium is installed, the animation plays in a browser.
pois_add_test(NAME render_tests SOURCES render_test.cpp LINK pois_framework)
target_include_directories(render_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests/workflow")
target_compile_definitions(render_tests PRIVATE
  POIS_EXECUTABLE="$<TARGET_FILE:pois>"
  POIS_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests"
  POIS_WORKFLOW_DIR="${PROJECT_SOURCE_DIR}/tests/workflow"
  POIS_TEST_PLUGIN_DIR="${POIS_TEST_PLUGIN_DIR}")
add_dependencies(render_tests pois pois-plugin-analytic pois-plugin-gaussian pois-plugin-linesearch
  pois-plugin-box2d pois-plugin-mujoco pois-plugin-testkit)
