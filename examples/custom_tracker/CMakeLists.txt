# An out-of-tree project against the installed rrbench package:
#   cmake -S examples/custom_tracker -B build-example -DCMAKE_PREFIX_PATH=<rrbench install prefix>
# builds the depth_centroid tracker twice: as a plugin that the rrbench program loads by name
# (RRBENCH_PLUGINS) and into score_benchmark, a program that runs and scores it through the
# libraries.
cmake_minimum_required(VERSION 3.18)
project(custom_tracker LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(rrbench 0.1 REQUIRED)

# The plugin: headers only; rrbench's symbols come from the program that loads it.
add_library(depth_centroid_plugin MODULE plugin.cpp register_tracker.cpp depth_centroid_tracker.cpp)
target_link_libraries(depth_centroid_plugin PRIVATE rrbench::plugin)

# Link-time registration: the tracker in a program of the user's own, on the rrbench libraries.
add_executable(score_benchmark score_benchmark.cpp register_tracker.cpp depth_centroid_tracker.cpp)
target_link_libraries(score_benchmark PRIVATE rrbench::tracker rrbench::dataset rrbench::metrics)
