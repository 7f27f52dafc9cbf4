# Installs pois to a temporary prefix, builds sdk/examples/point-mass against the
# installed package only, installs it there, and runs its manifest with the installed
# pois. Also checks that the installed app links neither Box2D, NLopt, MuJoCo nor MPI, that the
# installed mujoco plugin runs a Swimmer manifest from the models installed beside it, and
# that an out-of-tree build of the loader tests' testkit (a value function among its
# components) is listed by the installed pois.
add_test(NAME install.sdk_example
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk_example_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/sdk/examples/point-mass ${CMAKE_CURRENT_BINARY_DIR}/work
          ${PROJECT_SOURCE_DIR}/tests/registry/testkit/testkit.cpp)
set_tests_properties(install.sdk_example PROPERTIES LABELS install TIMEOUT 600 ENVIRONMENT "POIS_PLUGIN_PATH=")
