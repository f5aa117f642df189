# libFuzzer targets (issue 16), built with -DVSLSPH_FUZZ=ON and clang, best with
# -DVSLSPH_SANITIZE=address,undefined. `ctest -L slow -R fuzz_` runs each for
# VSLSPH_FUZZ_SECONDS (60 s) from the seeds; docs/reliability.md has the findings.
set(VSLSPH_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz_* test runs its target")
set(fuzz_dir ${CMAKE_CURRENT_BINARY_DIR}/data)

add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE vslsph_sim)
target_compile_definitions(make_seeds PRIVATE VSLSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(target scene mesh checkpoint particle_vdb)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE vslsph_sim)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(scene_fuzzer PRIVATE vslsph_surface)  # the surface section's parser

# Registered with or without VSLSPH_BUILD_TESTS: they run the fuzz targets, not GoogleTest.
add_test(NAME fuzz_seeds COMMAND make_seeds ${fuzz_dir})
set_tests_properties(fuzz_seeds PROPERTIES LABELS slow FIXTURES_SETUP fuzz_seeds ENVIRONMENT
                     "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:suppressions=${PROJECT_SOURCE_DIR}/tests/ubsan.supp")
foreach(target scene mesh checkpoint particle_vdb)
  set(dict)
  set(timeout 10)
  if(target STREQUAL scene)
    # One input with the tiny dragon's mesh takes 31 s in this build (its boundary sampling; 0.65 s in
    # Release): above that, an input is a hang.
    set(timeout 90)
    set(seeds ${PROJECT_SOURCE_DIR}/scenes)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/scene.dict)
  else()
    set(seeds ${fuzz_dir}/${target})
  endif()
  # -timeout: one input taking over 10 s (the scene target: 90 s) is a finding (a hang); -rss_limit_mb: so is 2 GiB, and (libFuzzer's
  # malloc limit defaults to it) so is any single allocation above 2 GiB. allocator_may_return_null: an impossible
  # malloc returns NULL as without ASan; ASan 14's operator new cannot throw std::bad_alloc and aborts instead.
  # UBSAN_OPTIONS: undefined behaviour is a finding too (clang's UBSan only prints and goes on by default),
  # less the library reports tests/ubsan.supp explains.
  add_test(NAME fuzz_${target}
           COMMAND ${target}_fuzzer -max_total_time=${VSLSPH_FUZZ_SECONDS} -timeout=${timeout} -rss_limit_mb=2048
                   -print_final_stats=1 ${dict} ${fuzz_dir}/corpus/${target} ${seeds})
  set_tests_properties(fuzz_${target} PROPERTIES LABELS slow FIXTURES_REQUIRED fuzz_seeds
                       TIMEOUT 600 ENVIRONMENT
                       "OMP_NUM_THREADS=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;ASAN_OPTIONS=allocator_may_return_null=1;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:suppressions=${PROJECT_SOURCE_DIR}/tests/ubsan.supp")
endforeach()
