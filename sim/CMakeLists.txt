# sim: particles, kernels, neighbour search, boundaries, solvers, effects,
# scene model and loader, time loop, checkpoints and particle frames.
file(GLOB_RECURSE SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vslsph_sim STATIC ${SIM_SOURCES})
target_include_directories(vslsph_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vslsph_sim
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX fmt::fmt
  PRIVATE OpenVDB::openvdb TBB::tbb assimp::assimp PkgConfig::BLOSC ZLIB::ZLIB)
