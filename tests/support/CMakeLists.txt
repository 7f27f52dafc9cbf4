# Shared by the tests that prove a hot path allocates nothing. Linked as an OBJECT library
# so its malloc family replaces glibc's in each test executable (give the executable
# ENABLE_EXPORTS to count the allocations of plugins it loads as well).
add_library(pois_test_allocation_counter OBJECT allocation_counter.cpp)
target_include_directories(pois_test_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pois_test_allocation_counter PRIVATE pois_warnings)
