# surface: particle frames -> OpenVDB level sets (per-particle radius), meshes.
# OpenVDB is included only by level_set_vdb.cpp and vdb_info.cpp.
file(GLOB SURFACE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vslsph_surface STATIC ${SURFACE_SOURCES})
target_include_directories(vslsph_surface PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vslsph_surface PUBLIC vslsph_sim PRIVATE OpenVDB::openvdb TBB::tbb)
