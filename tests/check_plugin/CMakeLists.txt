# `pois check-plugin`: the shipped plugins pass, each planted defect fails its check, and
# bad input is refused with exit 2. Each test runs the command through run_check_plugin.cmake.
pois_add_plugin(NAME defects SOURCES defects.cpp NO_INSTALL)
set_target_properties(pois-plugin-defects PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}")
set(defects "${POIS_TEST_PLUGIN_DIR}/pois-defects.so")

# pois_check_plugin_test(<name> <library> <exit> [FAIL <check>...] [ONLY] [ERROR <text>] [ARGS <arg>...])
function(pois_check_plugin_test name library expect_exit)
  cmake_parse_arguments(ARG "ONLY" "ERROR" "FAIL;ARGS" ${ARGN})
  set(defs -DPOIS=$<TARGET_FILE:pois> -DLIBRARY=${library} -DEXPECT_EXIT=${expect_exit})
  if(ARG_FAIL)
    string(REPLACE ";" "\\;" fail "${ARG_FAIL}")
    list(APPEND defs "-DEXPECT_FAIL=${fail}")
  endif()
  if(ARG_ARGS)
    string(REPLACE ";" "\\;" args "${ARG_ARGS}")
    list(APPEND defs "-DARGS=${args}")
  endif()
  if(ARG_ONLY)
    list(APPEND defs -DONLY=ON)
  endif()
  if(ARG_ERROR)
    list(APPEND defs "-DEXPECT_ERROR=${ARG_ERROR}")
  endif()
  add_test(NAME check_plugin.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_check_plugin.cmake)
  set_tests_properties(check_plugin.${name} PROPERTIES LABELS unit
    ENVIRONMENT "POIS_PLUGIN_PATH=${POIS_PLUGIN_BUILD_DIR}")
endfunction()

# The shipped plugins; pois and baselines hold the seven algorithms.
foreach(plugin analytic gaussian critics linesearch nlopt mujoco box2d pois baselines)
  if(TARGET pois-plugin-${plugin})
    pois_check_plugin_test(shipped.${plugin} ${plugin} 0 ONLY ARGS --steps 50)
  endif()
endforeach()
if(TARGET pois-plugin-mujoco)
  pois_check_plugin_test(shipped.mujoco.model mujoco 0 ONLY ARGS --component model --param model=swimmer.xml)
endif()
# An algorithm checked in the experiment of a shipped manifest instead of the default one.
pois_check_plugin_test(shipped.baselines.manifest baselines 0 ONLY
  ARGS --component pgpe --manifest ${PROJECT_SOURCE_DIR}/apps/manifests/baselines/lqg-pgpe.toml)
# The SDK's algorithm example, as tests/examples builds it in the tree.
pois_check_plugin_test(example.cross_entropy ${POIS_TEST_PLUGIN_DIR}/examples/pois-example-cross-entropy.so 0 ONLY)

# Each planted defect fails the matching check.
pois_check_plugin_test(defect.none ${defects} 0 ONLY ARGS --component point-mass)
pois_check_plugin_test(defect.nondeterministic ${defects} 1 FAIL "same seed, same trajectory"
  ARGS --component nondeterministic)
pois_check_plugin_test(defect.coupled_lanes ${defects} 1 ONLY
  FAIL "lanes independent of each other and of the lane count" ARGS --component coupled-lanes)
pois_check_plugin_test(defect.allocating_step ${defects} 1 ONLY FAIL "step() allocates nothing after warm-up"
  ARGS --component allocating-step)
pois_check_plugin_test(defect.non_finite ${defects} 1 ONLY
  FAIL "outputs finite for actions in the box and at its corners" ARGS --component non-finite)
pois_check_plugin_test(defect.outside_space ${defects} 1 ONLY FAIL "observations within the declared space"
  ARGS --component outside-space)
pois_check_plugin_test(defect.misplaced_range ${defects} 1 ONLY FAIL "declared ranges refused just outside"
  ARGS --component misplaced-range)
pois_check_plugin_test(defect.wrong_gradient ${defects} 1 ONLY FAIL "backward() against central differences"
  ARGS --component wrong-gradient)
pois_check_plugin_test(defect.coupled_columns ${defects} 1 ONLY
  FAIL "each column from its own parameters and state only" ARGS --component coupled-columns)
pois_check_plugin_test(defect.blind_step ${defects} 1 ONLY FAIL "never lowers the surrogate"
  ARGS --component blind-step)
pois_check_plugin_test(defect.unlimited_step ${defects} 1 ONLY FAIL "keeps to its evaluation limit"
  ARGS --component unlimited-step)
pois_check_plugin_test(defect.endless_optimizer ${defects} 1 ONLY FAIL "keeps to its iteration limits"
  ARGS --component endless)
pois_check_plugin_test(defect.block_mean ${defects} 1 ONLY FAIL "fit rounds additive over blocks and repeatable"
  ARGS --component block-mean)
pois_check_plugin_test(defect.algorithm_none ${defects} 0 ONLY ARGS --component defective-algorithm)
pois_check_plugin_test(defect.algorithm_nondeterministic ${defects} 1 FAIL "same batch, same update (twice)"
  ARGS --component defective-algorithm --param defect=nondeterministic)
pois_check_plugin_test(defect.algorithm_thread_dependent ${defects} 1 ONLY
  FAIL "the same update on 1, 2 and 3 threads" ARGS --component defective-algorithm --param defect=thread-dependent)
pois_check_plugin_test(defect.algorithm_forgetful ${defects} 1 ONLY FAIL "state() and restore() round-trip"
  ARGS --component defective-algorithm --param defect=forgetful)
pois_check_plugin_test(defect.algorithm_infinite_report ${defects} 1 ONLY FAIL "finite reports and parameters"
  ARGS --component defective-algorithm --param defect=infinite-report)
pois_check_plugin_test(defect.algorithm_swallows_nan ${defects} 1 ONLY
  FAIL "a non-finite episode survived or reported" ARGS --component defective-algorithm --param defect=swallows-nan)
pois_check_plugin_test(defect.algorithm_wrong_episode ${defects} 1 ONLY
  FAIL "a non-finite episode survived or reported" ARGS --component defective-algorithm --param defect=wrong-episode)
pois_check_plugin_test(defect.algorithm_refuses_defaults ${defects} 1 ONLY FAIL "defaults construct"
  ARGS --component defective-algorithm --param defect=unknown)

# Bad input: exit 2 with a message naming the flag or file.
pois_check_plugin_test(input.missing_library /nonexistent/pois-none.so 2 ERROR "/nonexistent/pois-none.so")
pois_check_plugin_test(input.unknown_plugin no-such-plugin 2 ERROR "no plugin library \"no-such-plugin\"")
pois_check_plugin_test(input.not_a_plugin ${CMAKE_CURRENT_SOURCE_DIR}/defects.cpp 2 ERROR "defects.cpp")
pois_check_plugin_test(input.unknown_component ${defects} 2 ERROR "--component nope" ARGS --component nope)
pois_check_plugin_test(input.param_without_component ${defects} 2 ERROR "--param needs --component"
  ARGS --param dt=0.1)
pois_check_plugin_test(input.unknown_param ${defects} 2 ERROR "--param speed=1"
  ARGS --component point-mass --param speed=1)
pois_check_plugin_test(input.param_out_of_range ${defects} 2 ERROR "--param dt=5"
  ARGS --component point-mass --param dt=5)
pois_check_plugin_test(input.steps ${defects} 2 ERROR "--steps 0" ARGS --steps 0)
pois_check_plugin_test(input.unknown_algorithm_setting ${defects} 2 ERROR "--param nope=1"
  ARGS --component defective-algorithm --param nope=1)
pois_check_plugin_test(input.missing_manifest ${defects} 2 ERROR "/nonexistent/experiment.toml"
  ARGS --component defective-algorithm --manifest /nonexistent/experiment.toml)
pois_check_plugin_test(input.manifest_without_algorithm ${defects} 2 ERROR "--manifest"
  ARGS --component point-mass --manifest ${PROJECT_SOURCE_DIR}/apps/manifests/lqg-ppois.toml)
pois_check_plugin_test(input.bad_manifest ${defects} 2 ERROR "lqg-ppois.toml"
  ARGS --component defective-algorithm --manifest ${PROJECT_SOURCE_DIR}/apps/manifests/lqg-ppois.toml)

# The checker's instruments (finite differences, the test surrogate).
pois_add_test(NAME conformance_tests SOURCES conformance_test.cpp LINK pois_conformance)
