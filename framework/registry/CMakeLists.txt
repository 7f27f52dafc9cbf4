target_sources(pois_framework PRIVATE plugin_library.cpp registry.cpp guarded.cpp elf_file.cpp)
