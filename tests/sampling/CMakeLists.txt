# Sampling and run reproducibility, and the validity of the shipped manifests.
set(POIS_SAMPLING_PLUGINS pois-plugin-analytic pois-plugin-gaussian pois-plugin-linesearch pois-plugin-nlopt
  pois-plugin-critics)
set(POIS_SAMPLING_MANIFESTS "${PROJECT_SOURCE_DIR}/apps/manifests")

pois_add_test(NAME sampling_test
  SOURCES sampler_rollout_test.cpp run_invariance_test.cpp manifests_test.cpp
  LINK pois_framework pois_analytic_components pois_gaussian_components)
target_include_directories(sampling_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/learning)
target_compile_definitions(sampling_test PRIVATE POIS_MANIFEST_DIR="${POIS_SAMPLING_MANIFESTS}")
add_dependencies(sampling_test ${POIS_SAMPLING_PLUGINS})
