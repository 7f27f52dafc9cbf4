target_sources(pois_framework PRIVATE
  bound.cpp
  pois_settings.cpp
  bound_surrogate.cpp
  offline_phase.cpp
  parallel_policy.cpp
  p_pois.cpp
  a_pois.cpp
  n_pois.cpp
  catalogue.cpp)
