# Every folder here with a CMakeLists.txt is one plugin library. Convention: a static
# library of the plugin's components (linked by tests too) plus pois_add_plugin() for the
# registration translation unit.
pois_add_subdirectories()
