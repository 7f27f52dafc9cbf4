# Open MPI (Debian: libopenmpi-dev, openmpi-bin). Optional: without it the tree builds
# without pois-mpi.
# The C API from C++ (MPI_CXX_SKIP_MPICXX: not the deprecated C++ bindings).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_library(pois_mpi STATIC mpi_communicator.cpp mpi_executor.cpp)
  target_include_directories(pois_mpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(pois_mpi PUBLIC pois_framework MPI::MPI_CXX PRIVATE pois_warnings)
endif()
