cmake_minimum_required(VERSION 3.18)
project(rrbench VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RRBENCH_TESTS "Build the Catch2 test suite and register it with CTest" ON)
option(RRBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RRBENCH_FUZZ "Build libFuzzer targets for the parsers (tests/fuzz; needs clang)" OFF)
option(RRBENCH_NATIVE "Compile for the host CPU (-march=native); recorded in run metadata" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs ml rgbd tracking video)
find_package(assimp 5 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(TBB REQUIRED)
find_package(nanoflann REQUIRED)
find_package(Threads REQUIRED)

# Options that every rrbench target carries; nothing is set globally.
add_library(rrbench_build_options INTERFACE)
target_compile_options(rrbench_build_options INTERFACE -Wall -Wextra -Wpedantic)
if(RRBENCH_SANITIZE)
  # -fno-sanitize-recover: an UndefinedBehaviorSanitizer finding aborts the test that made it
  # (by default UBSan only prints and the test passes).
  target_compile_options(rrbench_build_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=undefined
                                                         -fno-omit-frame-pointer)
  target_link_options(rrbench_build_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()
if(RRBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RRBENCH_FUZZ needs clang: cmake -DCMAKE_CXX_COMPILER=clang++ -DRRBENCH_FUZZ=ON")
  endif()
  target_compile_options(rrbench_build_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(rrbench_build_options INTERFACE -fsanitize=address,undefined)
endif()
if(RRBENCH_NATIVE)
  target_compile_options(rrbench_build_options INTERFACE -march=native)
  target_compile_definitions(rrbench_build_options INTERFACE RRBENCH_NATIVE=1)
endif()
target_compile_definitions(rrbench_build_options INTERFACE
  RRBENCH_VERSION="${PROJECT_VERSION}")

include(GNUInstallDirs)
include(cmake/rrbench_rooms.cmake)

add_subdirectory(dataset)
add_subdirectory(tracker)
add_subdirectory(metrics)
add_subdirectory(tools)
include(cmake/install.cmake)

if(RRBENCH_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()
if(RRBENCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
