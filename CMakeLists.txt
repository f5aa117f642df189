cmake_minimum_required(VERSION 3.22)
project(vslsph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VSLSPH_NATIVE "Compile with -march=native (turn off for portable binaries)" ON)
option(VSLSPH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VSLSPH_BUILD_BENCH "Build the Google Benchmark drivers" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)
# No FMA contraction: the (i, j) and (j, i) halves of a pair force must round
# identically wherever the compiler inlines them (exact momentum conservation).
add_compile_options(-ffp-contract=off)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
endif()
if(VSLSPH_NATIVE)
  add_compile_options(-march=native)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(VslsphDependencies)

add_subdirectory(sim)
add_subdirectory(surface)
add_subdirectory(render)
add_subdirectory(study)
add_subdirectory(apps)

if(VSLSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VSLSPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
