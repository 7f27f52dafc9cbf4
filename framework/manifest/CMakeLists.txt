target_sources(pois_framework PRIVATE document.cpp resolve.cpp)
