# End-to-end learning on the Box2D tasks through the paper manifests (apps/manifests/paper/).
# Minutes of CPU: label long, run with `ctest --test-dir build -L long`.
pois_add_test(NAME box2d_learning_test SOURCES cartpole_ppois_learning_test.cpp LINK pois_framework
  LABELS long)
target_compile_definitions(box2d_learning_test PRIVATE POIS_PAPER_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests/paper")
add_dependencies(box2d_learning_test pois-plugin-box2d pois-plugin-gaussian pois-plugin-linesearch)
