target_sources(pois_framework PRIVATE
  pois/bound.cpp
  pois/pois_settings.cpp
  pois/bound_surrogate.cpp
  pois/offline_phase.cpp
  pois/p_pois.cpp
  pois/a_pois.cpp
  pois/n_pois.cpp
  shared/parallel_policy.cpp
  validate_components.cpp
  catalogue.cpp)
