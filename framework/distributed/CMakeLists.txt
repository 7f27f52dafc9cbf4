target_sources(pois_framework PRIVATE communicator.cpp)
# The MPI implementation: a library of its own, linked only into pois-mpi (and its tests),
# so the framework core and plain `pois` carry no MPI.
add_subdirectory(mpi)
