# End-to-end learning on the Box2D tasks through the paper manifests (apps/manifests/paper/).
# About 15 s on two idle cores (under the issue's minute): part of the default suite.
pois_add_test(NAME box2d_learning_test SOURCES cartpole_ppois_learning_test.cpp LINK pois_framework
  LABELS learning)
target_compile_definitions(box2d_learning_test PRIVATE POIS_PAPER_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests/paper")
add_dependencies(box2d_learning_test pois-plugin-box2d pois-plugin-gaussian pois-plugin-linesearch)
