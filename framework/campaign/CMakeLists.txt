# Campaigns of many runs (sweeps, studies): the plan, run-or-resume decisions, executors,
# aggregation and statistics.
target_sources(pois_framework PRIVATE aggregate.cpp campaign.cpp child_pool.cpp cost.cpp cost_model.cpp csv_cells.cpp
                                      experiment_match.cpp output_directory.cpp overrides.cpp progress.cpp
                                      run_state.cpp statistics.cpp study_statistics.cpp)
target_link_libraries(pois_framework PRIVATE Boost::headers)
