# One GoogleTest executable per library; test files are tests/<library>/*_test.cpp.
# Labels: unit (fast, default), integration (end to end on tiny scenes, default), slow (studies; not in CI).
function(vslsph_add_test_suite name folder label)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VSLSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             VSLSPH_BINARY="$<TARGET_FILE:vslsph>")
  add_dependencies(${name} vslsph)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endfunction()

vslsph_add_test_suite(sim_tests sim unit vslsph_sim)
vslsph_add_test_suite(integration_tests integration integration vslsph_sim)
vslsph_add_test_suite(slow_tests slow slow vslsph_sim)
vslsph_add_test_suite(surface_tests surface unit vslsph_surface vslsph_sim)
vslsph_add_test_suite(render_tests render unit vslsph_render vslsph_sim)
