# The vslsph command line: thin; it parses, reports progress and calls the libraries.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(vslsph ${APP_SOURCES})
target_link_libraries(vslsph PRIVATE vslsph_study vslsph_render vslsph_surface vslsph_sim CLI11::CLI11 fmt::fmt TBB::tbb)
target_compile_definitions(vslsph PRIVATE VSLSPH_VERSION="${PROJECT_VERSION}")
