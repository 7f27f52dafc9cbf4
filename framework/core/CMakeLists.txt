target_sources(pois_framework PRIVATE version.cpp regular_file.cpp)
