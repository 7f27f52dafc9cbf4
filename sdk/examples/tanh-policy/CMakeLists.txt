# An out-of-tree action policy: uses only the installed pois package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pois prefix>
#   cmake --build build && cmake --install build --prefix <pois prefix>
#   pois run lqg-apois-tanh.toml
cmake_minimum_required(VERSION 3.25)
project(pois_example_tanh_policy LANGUAGES CXX)

find_package(pois 0.1 REQUIRED)

# Builds pois-tanh-policy.so; manifests name it plugin = "tanh-policy".
pois_add_plugin(NAME tanh-policy SOURCES tanh_policy.cpp)
