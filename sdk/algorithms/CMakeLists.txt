# The algorithm toolkit, pois::algorithms (libpois-algorithms.so): importance weights and
# estimators, the bounds and the offline loop, natural-gradient directions, conjugate
# gradient, Adam, GAE, the ordered block sums and ParallelPolicy, and the worker pool and
# batch layout they run on. Algorithm plugins link it (under --no-undefined), and so does
# the host, which shares the pool and the layout with them: one copy in every process.
add_library(pois_algorithms SHARED
  batch_layout.cpp
  worker_pool.cpp
  validate_components.cpp
  importance_sampling.cpp
  bound.cpp
  bound_surrogate.cpp
  offline_phase.cpp
  pois_settings.cpp
  adam.cpp
  advantages.cpp
  block_sums.cpp
  conjugate_gradient.cpp
  fisher_vector_product.cpp
  gradient_step.cpp
  parallel_policy.cpp
  value_fit.cpp)
add_library(pois::algorithms ALIAS pois_algorithms)
set_target_properties(pois_algorithms PROPERTIES
  EXPORT_NAME algorithms
  OUTPUT_NAME pois-algorithms
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/lib"
  INSTALL_RPATH "")
target_link_libraries(pois_algorithms PUBLIC pois_sdk Threads::Threads PRIVATE pois_warnings)
target_link_options(pois_algorithms PRIVATE "LINKER:--no-undefined")
install(TARGETS pois_algorithms EXPORT poisTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
