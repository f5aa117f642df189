# Google Benchmark drivers (never timed unit tests): see docs/benchmarks.md.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE vslsph_sim benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE VSLSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# Drivers of the other libraries link them too.
if(TARGET render_bench)
  target_link_libraries(render_bench PRIVATE vslsph_render)
endif()
