# The fuzz targets (docs/testing.md, "Fuzzing"). With PILESAFE_FUZZ (the `fuzz` preset, clang)
# each is a libFuzzer program <name>_fuzz, built by the target `fuzzers`. In the normal build
# each is also a replay program that ctest runs (fuzz.<name>) over the seeds that
# pilesafe-fuzz-seeds writes and the regression inputs of tests/data/fuzz/<name>/.
set(seeds_dir ${CMAKE_CURRENT_BINARY_DIR}/seeds)

add_executable(pilesafe-fuzz-seeds make_seeds.cc)
pilesafe_target_defaults(pilesafe-fuzz-seeds)
target_link_libraries(pilesafe-fuzz-seeds PRIVATE pilesafe::io pilesafe::pcd pilesafe::capture pilesafe::proto
                                                   pilesafe::lms200)

if(PILESAFE_FUZZ)
  add_custom_target(fuzzers DEPENDS pilesafe-fuzz-seeds)
elseif(PILESAFE_BUILD_TESTS)
  add_test(NAME fuzz.seeds COMMAND pilesafe-fuzz-seeds ${seeds_dir} ${PROJECT_SOURCE_DIR}/tests/data)
  set_tests_properties(fuzz.seeds PROPERTIES FIXTURES_SETUP fuzz_seeds)
endif()

# pilesafe_fuzz_target(<name> [EXTRA_CORPUS dir...] LINKS ...)
function(pilesafe_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "EXTRA_CORPUS;LINKS" ${ARGN})
  set(corpus ${PROJECT_SOURCE_DIR}/tests/data/fuzz/${name} ${seeds_dir}/${name} ${ARG_EXTRA_CORPUS})
  if(PILESAFE_FUZZ)
    add_executable(${name}_fuzz ${name}_fuzz.cc)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers ${name}_fuzz)
    set(program ${name}_fuzz)
  else()
    add_executable(${name}_fuzz_replay ${name}_fuzz.cc replay_main.cc)
    add_test(NAME fuzz.${name} COMMAND ${name}_fuzz_replay ${corpus})
    set_tests_properties(fuzz.${name} PROPERTIES FIXTURES_REQUIRED fuzz_seeds)
    set(program ${name}_fuzz_replay)
  endif()
  pilesafe_target_defaults(${program})
  target_link_libraries(${program} PRIVATE ${ARG_LINKS})
  # The corpus folders, for tools/fuzz.sh: regression inputs first, then the seeds.
  string(REPLACE ";" "\n" lines "${corpus}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}.corpus "${lines}\n")
endfunction()

pilesafe_fuzz_target(scene_json LINKS pilesafe::io)
pilesafe_fuzz_target(service_config EXTRA_CORPUS ${PROJECT_SOURCE_DIR}/deploy/config ${PROJECT_SOURCE_DIR}/deploy/demo
                     LINKS pilesafe::service_common pilesafe::data_dir)
pilesafe_fuzz_target(pcd LINKS pilesafe::pcd)
pilesafe_fuzz_target(capture LINKS pilesafe::capture)
pilesafe_fuzz_target(detected_objects LINKS pilesafe::service_common)
pilesafe_fuzz_target(refined_objects LINKS pilesafe::service_common)
pilesafe_fuzz_target(support_graph LINKS pilesafe::service_common)
pilesafe_fuzz_target(point_cloud LINKS pilesafe::service_common pilesafe::detect pilesafe::sensor)
pilesafe_fuzz_target(messages LINKS pilesafe::service_common)
pilesafe_fuzz_target(lms2xx LINKS pilesafe::lms200)
pilesafe_fuzz_target(tof LINKS pilesafe::depth)
