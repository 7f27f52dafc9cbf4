# An out-of-tree pois plugin: uses only the installed pois package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pois prefix>
#   cmake --build build && cmake --install build --prefix <pois prefix>
#   pois run point-mass-ppois.toml
cmake_minimum_required(VERSION 3.25)
project(pois_example_point_mass LANGUAGES CXX)

find_package(pois 0.1 REQUIRED)

# Builds pois-point-mass.so; manifests name it plugin = "point-mass".
pois_add_plugin(NAME point-mass SOURCES point_mass.cpp)
