# One GoogleTest executable per library; test files are tests/<library>/*_test.cpp.
# Labels: unit (fast, default), integration (end to end on tiny scenes, default), slow (studies; not in CI).
# The suites that run the `vslsph` binary (VSLSPH_BINARY) are built after it; the others need only their
# libraries, so that the sanitizer build of scripts/test builds no more than the suites it runs.
set(vslsph_suites_running_the_cli integration_tests mesh_tests reliability_tests slow_tests study_integration_tests)
function(vslsph_add_test_suite name folder label)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VSLSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(name IN_LIST vslsph_suites_running_the_cli)
    # Only these see the binary's path: a suite outside the list that reaches for it does not compile.
    target_compile_definitions(${name} PRIVATE VSLSPH_BINARY="$<TARGET_FILE:vslsph>")
    add_dependencies(${name} vslsph)
  endif()
  # Passive OpenMP waits: CTest runs suites side by side on 2 cores, and
  # spinning threads of one test then starve the other (tests ran 100x slower).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label} ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endfunction()

vslsph_add_test_suite(sim_tests sim unit vslsph_sim)
vslsph_add_test_suite(solver_tests solvers unit vslsph_sim)
vslsph_add_test_suite(mesh_tests mesh unit vslsph_sim)
vslsph_add_test_suite(integration_tests integration integration vslsph_sim)
vslsph_add_test_suite(slow_tests slow slow vslsph_sim)
vslsph_add_test_suite(stability_tests stability stability vslsph_sim)
vslsph_add_test_suite(surface_tests surface unit vslsph_surface vslsph_sim)
vslsph_add_test_suite(render_tests render unit vslsph_render vslsph_sim)
vslsph_add_test_suite(effect_tests effects unit vslsph_sim)
# Reliability (issue 16): hostile inputs, kills, signals, write failures; the long part is slow.
vslsph_add_test_suite(reliability_tests reliability unit vslsph_sim vslsph_surface vslsph_render)
vslsph_add_test_suite(reliability_slow_tests reliability/slow slow vslsph_sim vslsph_surface)

# ThreadSanitizer + Archer over the OpenMP passes of the solver, simulation, effect and stability suites
# and the ray tracer (issue 16): its own clang build in build-tsan/ (10 minutes cold here), so in the slow
# set. Exit code 77: clang-14 or Archer (libomp-14-dev) is not installed, reported as skipped.
add_test(NAME tsan_openmp_suites COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_sanitized --thread)
set_tests_properties(tsan_openmp_suites PROPERTIES LABELS slow TIMEOUT 10800 SKIP_RETURN_CODE 77)

# DCC round trips (tests/dcc/): our VDB caches read by readers that are not our code. They run
# Debian's /usr/bin/python3 (python3-openvdb lives there), preferred over a python3 on PATH.
# Exit code 77 means skipped (pyopenvdb or blender not installed). The Blender test is labelled
# dcc, outside the fast set (scripts/test excludes slow|dcc): `ctest -L dcc`.
find_program(VSLSPH_DCC_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(VSLSPH_DCC_PYTHON NAMES python3)
if(VSLSPH_DCC_PYTHON)
  set(vslsph_dcc_python ${VSLSPH_DCC_PYTHON})
else()
  set(vslsph_dcc_python sh -c "echo 'SKIP: no python3 found when configuring'; exit 77" --)
endif()
add_test(NAME dcc_pyopenvdb_reads_surface_and_points
         COMMAND ${vslsph_dcc_python} ${CMAKE_CURRENT_SOURCE_DIR}/dcc/pyopenvdb_check.py
                 --vslsph $<TARGET_FILE:vslsph> --scene ${PROJECT_SOURCE_DIR}/scenes/tests/dam_break_3d_tiny.json)
set_tests_properties(dcc_pyopenvdb_reads_surface_and_points PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 300)
add_test(NAME dcc_blender_imports_and_renders_volume
         COMMAND ${vslsph_dcc_python} ${CMAKE_CURRENT_SOURCE_DIR}/dcc/blender_check.py
                 --vslsph $<TARGET_FILE:vslsph> --scene ${PROJECT_SOURCE_DIR}/scenes/tests/dam_break_3d_tiny.json
                 --png ${PROJECT_SOURCE_DIR}/docs/img/blender_volume.png)
set_tests_properties(dcc_blender_imports_and_renders_volume PROPERTIES LABELS dcc SKIP_RETURN_CODE 77 TIMEOUT 1800)
# Studies (issue 11): front extraction and study-file checks (unit); the tiny study end to end (integration).
vslsph_add_test_suite(study_tests study unit vslsph_study vslsph_sim)
vslsph_add_test_suite(study_integration_tests study/integration integration vslsph_study vslsph_sim)
