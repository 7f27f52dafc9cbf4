target_sources(pois_framework PRIVATE checkpoint.cpp atomic_file.cpp)
