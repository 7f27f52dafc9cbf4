# The POIS family as algorithms (pois-pois.so): P-POIS, N-POIS and A-POIS, written against
# the SDK and its toolkit (pois::algorithms) like any out-of-tree algorithm. The static
# library serves the tests too.
add_library(pois_pois_algorithms STATIC p_pois.cpp n_pois.cpp a_pois.cpp)
target_include_directories(pois_pois_algorithms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pois_pois_algorithms PUBLIC pois::sdk pois::algorithms PRIVATE pois_warnings)

pois_add_plugin(NAME pois SOURCES register.cpp LINK pois_pois_algorithms)
