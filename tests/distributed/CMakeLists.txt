# pois-mpi against pois (distributed_test.sh): bit-identical runs for 1, 2 and 3 ranks,
# resume on another number of ranks, a failing rank, sweeps. Built when MPI is found.
if(NOT TARGET pois-mpi)
  return()
endif()
pois_add_plugin(NAME mpitest SOURCES rank_failing.cpp NO_INSTALL)
set_target_properties(pois-plugin-mpitest PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${POIS_TEST_PLUGIN_DIR}")

set(script ${CMAKE_CURRENT_SOURCE_DIR}/distributed_test.sh)
set(manifests ${PROJECT_SOURCE_DIR}/apps/manifests)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(bin ${PROJECT_BINARY_DIR}/bin)
# Small batches: the tests compare, they do not learn.
set(small --set run.iterations=4 --set run.episodes=20 --set run.horizon=200)
function(pois_distributed_test name)
  add_test(NAME distributed.${name} COMMAND bash ${script} ${ARGN})
  set_tests_properties(distributed.${name} PROPERTIES LABELS distributed TIMEOUT 300 PROCESSORS 2
    ENVIRONMENT "POIS_PLUGIN_PATH=${POIS_TEST_PLUGIN_DIR}:${POIS_PLUGIN_BUILD_DIR}")
endfunction()
pois_distributed_test(identity_classic_ppois identity ${bin} ${work}/classic-ppois
  ${manifests}/cartpole-classic-ppois.toml "1 2 3" ${small})
pois_distributed_test(identity_classic_apois identity ${bin} ${work}/classic-apois
  ${manifests}/cartpole-classic-apois.toml "1 2 3" ${small})
pois_distributed_test(identity_box2d_ppois identity ${bin} ${work}/box2d-ppois
  ${manifests}/paper/cartpole-ppois.toml "1 2 3" ${small})
pois_distributed_test(identity_deep_apois identity ${bin} ${work}/deep-apois
  ${manifests}/paper/cartpole-apois-deep.toml "1 2 3" --set run.iterations=3 --set run.episodes=10
  --set run.horizon=100 --set algorithm.max_offline_iterations=3)
pois_distributed_test(identity_classic_apois_natural identity ${bin} ${work}/classic-apois-natural
  ${manifests}/cartpole-classic-apois.toml "2 3" ${small} --set algorithm.natural_gradient=true)
# TRPO and PPO keep the steps on their ranks (only sums cross; other ranks' steps are NaN):
# TRPO with rllab's linear-feature critic, PPO with its mlp critic, a deep TRPO.
pois_distributed_test(identity_trpo identity ${bin} ${work}/trpo ${manifests}/baselines/cartpole-classic-trpo.toml
  "1 2 3" ${small})
pois_distributed_test(identity_ppo identity ${bin} ${work}/ppo ${manifests}/baselines/cartpole-classic-ppo.toml
  "1 2 3" ${small} --set value_function.component=mlp --set algorithm.epochs=3)
pois_distributed_test(identity_deep_trpo identity ${bin} ${work}/deep-trpo ${manifests}/paper/cartpole-trpo-deep.toml
  "1 2 3" --set run.iterations=3 --set run.episodes=10 --set run.horizon=100)
pois_distributed_test(resume_ppo resume ${bin} ${work}/resume-ppo ${CMAKE_CURRENT_SOURCE_DIR}/walk-ppo.toml)
# The parameter-based algorithms on 2 ranks (they exchange (theta, R) per episode).
foreach(case npois:paper/cartpole-npois-deep pgpe:baselines/cartpole-classic-pgpe)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 algorithm)
  list(GET parts 1 file)
  pois_distributed_test(identity_${algorithm} identity ${bin} ${work}/${algorithm} ${manifests}/${file}.toml
    "2" ${small})
endforeach()
# REINFORCE / G(PO)MDP keep each rank's steps (Algorithm::distribute): every baseline's sums
# in block order.
foreach(case reinforce:optimal reinforce:mean reinforce:value gpomdp:optimal gpomdp:mean gpomdp:none
             gpomdp:value)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 estimator)
  list(GET parts 1 baseline)
  pois_distributed_test(identity_${estimator}_${baseline} identity ${bin} ${work}/${estimator}-${baseline}
    ${CMAKE_CURRENT_SOURCE_DIR}/cartpole-reinforce.toml "1 2 3" --set algorithm.estimator=${estimator}
    --set algorithm.baseline=${baseline})
endforeach()
pois_distributed_test(resume_other_ranks_reinforce resume ${bin} ${work}/resume-reinforce
  ${CMAKE_CURRENT_SOURCE_DIR}/walk-reinforce.toml)
pois_distributed_test(resume_other_ranks resume ${bin} ${work}/resume ${CMAKE_CURRENT_SOURCE_DIR}/walk-ppois.toml)
pois_distributed_test(failing_rank failure ${bin} ${work}/failure ${CMAKE_CURRENT_SOURCE_DIR}/walk-ppois.toml)
pois_distributed_test(failing_rank_in_update update-failure ${bin} ${work}/update-failure
  ${CMAKE_CURRENT_SOURCE_DIR}/walk-ppo.toml)
pois_distributed_test(signal_to_rank_1 signal ${bin} ${work}/signal ${CMAKE_CURRENT_SOURCE_DIR}/walk-ppois.toml)
pois_distributed_test(study study ${bin} ${work}/study ${CMAKE_CURRENT_SOURCE_DIR}/walk-ppois.toml)
pois_distributed_test(sweep sweep ${bin} ${work}/sweep ${manifests}/cartpole-classic-ppois.toml
  --set run.iterations=4 --set run.episodes=20 --set run.horizon=200)
