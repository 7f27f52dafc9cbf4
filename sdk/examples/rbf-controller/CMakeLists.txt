# An out-of-tree controller: uses only the installed pois package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pois prefix>
#   cmake --build build && cmake --install build --prefix <pois prefix>
#   pois run mountain-car-ppois-rbf.toml
cmake_minimum_required(VERSION 3.25)
project(pois_example_rbf_controller LANGUAGES CXX)

find_package(pois 0.1 REQUIRED)

# Builds pois-rbf-controller.so; manifests name it plugin = "rbf-controller".
pois_add_plugin(NAME rbf-controller SOURCES rbf_controller.cpp)
