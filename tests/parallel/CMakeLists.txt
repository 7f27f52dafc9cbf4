# The worker pool, and batched policy work split over it.
pois_add_test(NAME parallel_test
  SOURCES worker_pool_test.cpp parallel_policy_test.cpp block_sums_test.cpp
  LINK pois_framework pois_pois_algorithms pois_baselines_algorithms pois_gaussian_components pois_linesearch_components)
target_include_directories(parallel_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/algorithms)
target_include_directories(parallel_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
