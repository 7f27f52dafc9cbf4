# An out-of-tree optimizer: uses only the installed pois package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pois prefix>
#   cmake --build build && cmake --install build --prefix <pois prefix>
#   pois run lqg-ppois-projected-adam.toml
cmake_minimum_required(VERSION 3.25)
project(pois_example_projected_adam LANGUAGES CXX)

find_package(pois 0.1 REQUIRED)

# Builds pois-projected-adam.so; manifests name it plugin = "projected-adam".
pois_add_plugin(NAME projected-adam SOURCES projected_adam.cpp)
