# tests/plugins/<name>/: the tests of plugins/<name>.
pois_add_subdirectories()
