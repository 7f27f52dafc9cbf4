target_sources(pois_framework PRIVATE batch_budget.cpp experiment.cpp run_loop.cpp)
