if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pois/CMakeLists.txt)
  add_subdirectory(pois)
endif()
install(DIRECTORY manifests/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pois/manifests)
