target_sources(pois_framework PRIVATE batch_budget.cpp batch_file.cpp experiment.cpp progress_table.cpp run_directory.cpp run_record.cpp
                                      run_lock.cpp run_loop.cpp)
