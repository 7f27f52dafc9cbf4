# Learning tests: the real manifests of apps/manifests driven through the framework API.
set(POIS_LEARNING_PLUGINS pois-plugin-analytic pois-plugin-gaussian pois-plugin-linesearch pois-plugin-nlopt)

pois_add_test(NAME lqg_learning_test
  SOURCES lqg_learning_test.cpp
  LINK pois_framework pois_analytic_components)
target_compile_definitions(lqg_learning_test PRIVATE POIS_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests")
add_dependencies(lqg_learning_test ${POIS_LEARNING_PLUGINS})

# Ten seeds of P-POIS on the cart-pole (parabolic and NLopt), about a second or two.
pois_add_test(NAME cartpole_ppois_learning_test
  SOURCES cartpole_ppois_learning_test.cpp
  LINK pois_framework)
target_compile_definitions(cartpole_ppois_learning_test PRIVATE POIS_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests")
add_dependencies(cartpole_ppois_learning_test ${POIS_LEARNING_PLUGINS})

# Ten seeds of 50 A-POIS iterations: about 40 s of CPU (77 s of wall time on two cores
# shared with other builds); short enough for the default suite.
pois_add_test(NAME cartpole_apois_learning_test
  SOURCES cartpole_apois_learning_test.cpp
  LINK pois_framework
  LABELS learning)
target_compile_definitions(cartpole_apois_learning_test PRIVATE POIS_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests")
add_dependencies(cartpole_apois_learning_test ${POIS_LEARNING_PLUGINS})

# The baselines, seeds 1-5: LQG (8 s) and 100 iterations of the classic cart-pole (about
# 2 minutes of wall time on the shared 2-core machine, PPO 80 s of it), both in the default
# suite; the cart-pole one labelled learning like the A-POIS one.
pois_add_test(NAME baselines_lqg_learning_test
  SOURCES baselines_learning_test.cpp
  LINK pois_framework pois_analytic_components)
target_compile_definitions(baselines_lqg_learning_test PRIVATE POIS_BASELINES_CARTPOLE=0)
pois_add_test(NAME baselines_cartpole_learning_test
  SOURCES baselines_learning_test.cpp
  LINK pois_framework pois_analytic_components
  LABELS learning)
target_compile_definitions(baselines_cartpole_learning_test PRIVATE POIS_BASELINES_CARTPOLE=1)
foreach(t baselines_lqg_learning_test baselines_cartpole_learning_test)
  target_compile_definitions(${t} PRIVATE POIS_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests")
  add_dependencies(${t} ${POIS_LEARNING_PLUGINS} pois-plugin-critics)
endforeach()
