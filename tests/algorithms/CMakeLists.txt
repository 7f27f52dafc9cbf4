pois_add_test(NAME algorithms_test
  SOURCES estimators_test.cpp surrogate_gradient_test.cpp offline_phase_test.cpp algorithm_plugins_test.cpp
  LINK pois_framework pois_pois_algorithms pois_baselines_algorithms pois_gaussian_components pois_linesearch_components)
pois_add_test(NAME algorithms_learning_test
  SOURCES learning_test.cpp
  LINK pois_framework pois_pois_algorithms pois_baselines_algorithms pois_gaussian_components pois_linesearch_components)
pois_add_test(NAME algorithms_allocation_test
  SOURCES allocation_test.cpp
  LINK pois_framework pois_pois_algorithms pois_baselines_algorithms pois_gaussian_components pois_linesearch_components pois_test_allocation_counter)
pois_add_test(NAME n_pois_test
  SOURCES n_pois_test.cpp
  LINK pois_framework pois_pois_algorithms pois_baselines_algorithms pois_gaussian_components pois_linesearch_components)
pois_add_test(NAME deep_learning_test
  SOURCES deep_learning_test.cpp
  LINK pois_framework pois_pois_algorithms pois_baselines_algorithms)
add_dependencies(deep_learning_test pois-plugin-gaussian pois-plugin-box2d pois-plugin-linesearch pois-plugin-pois)
# The baselines: building blocks against hand computations, estimators against closed forms.
pois_add_test(NAME baselines_test
  SOURCES baselines_test.cpp policy_gradient_test.cpp policy_gradient_ranks_test.cpp
  LINK pois_framework pois_pois_algorithms pois_baselines_algorithms pois_gaussian_components pois_analytic_components)
# The host's critic fit by summed rounds: identical for any number of (simulated) ranks.
pois_add_test(NAME value_fit_test
  SOURCES value_fit_test.cpp
  LINK pois_framework pois_pois_algorithms pois_baselines_algorithms pois_critics_components)
add_dependencies(algorithms_test pois-plugin-pois pois-plugin-baselines)
