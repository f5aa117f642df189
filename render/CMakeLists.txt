# render: Embree ray tracing of the fluid surface mesh (render/*.cpp), OSMesa
# particle previews (render/preview/), tone mapping, PNG and video assembly.
# OpenVDB is never included here: the surface stage hands over PLY meshes.
file(GLOB_RECURSE RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vslsph_render STATIC ${RENDER_SOURCES})
target_include_directories(vslsph_render PUBLIC ${PROJECT_SOURCE_DIR})
# PkgConfig::STB before assimp: libdraco (pulled in by assimp) also exports stbi_* symbols.
target_link_libraries(vslsph_render
  PUBLIC vslsph_sim
  PRIVATE vslsph_surface PkgConfig::STB embree assimp::assimp PkgConfig::OSMESA OpenMP::OpenMP_CXX fmt::fmt)
