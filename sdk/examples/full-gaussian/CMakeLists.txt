# An out-of-tree hyperpolicy and its divergence: uses only the installed pois package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pois prefix>
#   cmake --build build && cmake --install build --prefix <pois prefix>
#   pois run lqg-ppois-full-gaussian.toml
cmake_minimum_required(VERSION 3.25)
project(pois_example_full_gaussian LANGUAGES CXX)

find_package(pois 0.1 REQUIRED)

# Builds pois-full-gaussian.so; manifests name it plugin = "full-gaussian".
pois_add_plugin(NAME full-gaussian SOURCES full_gaussian.cpp)
