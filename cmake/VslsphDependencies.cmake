# Every third-party library the product uses, found from Debian 12 packages
# (see docs/dependencies.md and scripts/setup for the package names).

find_package(PkgConfig REQUIRED)

# Debian installs OpenVDB's find module here; it also takes over TBB's lookup.
list(APPEND CMAKE_MODULE_PATH "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenVDB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
# Blosc and zlib: what OpenVDB compresses with; sim/io/vdb_size_check.cpp checks blocks before OpenVDB reads them.
pkg_check_modules(BLOSC REQUIRED IMPORTED_TARGET blosc)
find_package(ZLIB REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# Debian's libstb.so already holds the implementations: never define STB_*_IMPLEMENTATION.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

if(VSLSPH_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(VSLSPH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
