# An out-of-tree step rule: uses only the installed pois package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pois prefix>
#   cmake --build build && cmake --install build --prefix <pois prefix>
#   pois run lqg-ppois-armijo.toml
cmake_minimum_required(VERSION 3.25)
project(pois_example_armijo_step LANGUAGES CXX)

find_package(pois 0.1 REQUIRED)

# Builds pois-armijo-step.so; manifests name it plugin = "armijo-step".
pois_add_plugin(NAME armijo-step SOURCES armijo_step.cpp)
