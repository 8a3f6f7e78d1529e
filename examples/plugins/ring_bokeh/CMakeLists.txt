# An out-of-tree Sweep plugin: build it against an installed Sweep,
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/sweep/is/installed && cmake --build build
# then load it with `sweep render scene.json --plugin build/libring_bokeh.so`, a scene's
# "plugins": ["build/libring_bokeh.so"], or by name with SWEEP_PLUGIN_PATH=build ("ring_bokeh").
cmake_minimum_required(VERSION 3.25)
project(ring_bokeh LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Sweep 0.2 REQUIRED)  # 0.x: each minor version is a new plugin ABI
add_library(ring_bokeh MODULE ring_bokeh.cpp)
target_link_libraries(ring_bokeh PRIVATE Sweep::core)
