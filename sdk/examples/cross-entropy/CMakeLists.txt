# An out-of-tree algorithm: uses only the installed pois package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pois prefix>
#   cmake --build build && cmake --install build --prefix <pois prefix>
#   pois run lqg-cem.toml
cmake_minimum_required(VERSION 3.25)
project(pois_example_cross_entropy LANGUAGES CXX)

find_package(pois 0.1 REQUIRED)

# Builds pois-cross-entropy.so; manifests name the algorithm name = "cross-entropy". It
# links the algorithm toolkit (libpois-algorithms.so) for validate_components().
pois_add_plugin(NAME cross-entropy SOURCES cross_entropy.cpp LINK pois::algorithms)
