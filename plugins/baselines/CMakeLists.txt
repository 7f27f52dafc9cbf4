# The baselines as algorithms (pois-baselines.so): REINFORCE/G(PO)MDP and PGPE (policy
# gradients), TRPO and PPO (trust regions), on the SDK and its toolkit. The static library
# serves the tests too.
add_library(pois_baselines_algorithms STATIC reinforce.cpp pgpe.cpp trpo.cpp ppo.cpp)
target_include_directories(pois_baselines_algorithms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pois_baselines_algorithms PUBLIC pois::sdk pois::algorithms PRIVATE pois_warnings)

pois_add_plugin(NAME baselines SOURCES register.cpp LINK pois_baselines_algorithms)
