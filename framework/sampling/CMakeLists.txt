target_sources(pois_framework PRIVATE actor.cpp sampler.cpp)
