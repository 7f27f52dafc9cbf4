target_sources(pois_framework PRIVATE experiment.cpp run_loop.cpp)
