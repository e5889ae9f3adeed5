# pilesafe_unit_test(<name> <source> LINKS ...): one GoogleTest program, tests discovered by ctest.
function(pilesafe_unit_test name source)
  cmake_parse_arguments(ARG "" "" "LINKS" ${ARGN})
  add_executable(${name} ${source})
  pilesafe_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LINKS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

pilesafe_unit_test(shape_test geometry/shape_test.cc LINKS pilesafe::geometry)
pilesafe_unit_test(convex_polyhedron_test geometry/convex_polyhedron_test.cc LINKS pilesafe::geometry)
