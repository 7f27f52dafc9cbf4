# An out-of-tree value function (critic): uses only the installed pois package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pois prefix>
#   cmake --build build && cmake --install build --prefix <pois prefix>
#   pois run lqg-reinforce-time-baseline.toml
cmake_minimum_required(VERSION 3.25)
project(pois_example_time_baseline LANGUAGES CXX)

find_package(pois 0.1 REQUIRED)

# Builds pois-time-baseline.so; manifests name it plugin = "time-baseline".
pois_add_plugin(NAME time-baseline SOURCES time_baseline.cpp)
