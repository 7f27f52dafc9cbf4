target_sources(pois_framework PRIVATE worker_pool.cpp)
