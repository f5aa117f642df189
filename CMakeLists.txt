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
option(VSLSPH_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; docs/reliability.md)" OFF)
set(VSLSPH_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (docs/reliability.md)")

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)
# No FMA contraction: the (i, j) and (j, i) halves of a pair force must round
# identically wherever the compiler inlines them (exact momentum conservation).
add_compile_options(-ffp-contract=off)
# sqrt without errno: nothing reads errno, and a sqrt that may set it is a call
# the vectoriser cannot turn into a vector instruction (the pair loops need it).
# Results are unchanged: sqrt is correctly rounded either way.
add_compile_options(-fno-math-errno)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
endif()
if(VSLSPH_NATIVE)
  add_compile_options(-march=native)
endif()

if(VSLSPH_SANITIZE)
  # Line tables only: symbolised reports without full debug info's build time.
  add_compile_options(-fsanitize=${VSLSPH_SANITIZE} -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${VSLSPH_SANITIZE})
endif()
if(VSLSPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VSLSPH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage for every library; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(VslsphDependencies)

# A fuzz build without tests needs sim/ and surface/ only: the other stages are built on demand.
if(VSLSPH_FUZZ AND NOT VSLSPH_BUILD_TESTS)
  set(vslsph_stage_all EXCLUDE_FROM_ALL)
endif()
add_subdirectory(sim)
add_subdirectory(surface)
add_subdirectory(render ${vslsph_stage_all})
add_subdirectory(study ${vslsph_stage_all})
add_subdirectory(apps ${vslsph_stage_all})

if(VSLSPH_BUILD_TESTS OR VSLSPH_FUZZ)
  enable_testing()  # the fuzz_* ctests (fuzz/CMakeLists.txt) need no GoogleTest
endif()
if(VSLSPH_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(VSLSPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VSLSPH_FUZZ)
  add_subdirectory(fuzz)
endif()
