# Installs pois to a temporary prefix; checks that the docs, the study files and the example
# projects are installed under share/pois/ (the examples equal to sdk/examples/), that every
# manifest a study file names resolves there, validates, and that `pois study` runs an
# installed study file (one seed, one iteration). Builds share/pois/examples/point-mass and every other
# example (a step rule, an action policy, a controller, a hyperpolicy with its divergence,
# an optimizer, a value function, an algorithm) against the installed package only,
# without a build type (pois_add_plugin's Release default), installs each there, and runs its manifest
# with the installed pois: complete, finite returns, and learning where it says so; the
# algorithm (cross-entropy) passes `pois check-plugin`. Also checks that the installed app
# links neither Box2D, NLopt, MuJoCo nor MPI and contains none of the seven algorithms
# (`pois plugins` lists them under pois-pois.so and pois-baselines.so), that the
# installed mujoco plugin runs a Swimmer manifest from the models installed beside it, and
# that an out-of-tree build of the loader tests' testkit (a value function among its
# components) is listed by the installed pois.
add_test(NAME install.sdk_example
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk_example_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/sdk/examples/point-mass ${CMAKE_CURRENT_BINARY_DIR}/work
          ${PROJECT_SOURCE_DIR}/tests/registry/testkit/testkit.cpp)
set_tests_properties(install.sdk_example PROPERTIES LABELS install TIMEOUT 1800 ENVIRONMENT "POIS_PLUGIN_PATH=")
