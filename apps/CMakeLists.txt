add_subdirectory(pois)
# The ready-made manifests, for users of an installed pois.
install(DIRECTORY manifests/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pois/manifests)
