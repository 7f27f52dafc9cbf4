add_subdirectory(pois)
# The ready-made manifests and the study files, for users of an installed pois. Side by
# side as in the source tree, so a study file's manifest paths ("../manifests/paper/...",
# relative to the study file) resolve from <prefix>/share/pois/studies/ too.
install(DIRECTORY manifests/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pois/manifests)
install(DIRECTORY studies/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pois/studies)
