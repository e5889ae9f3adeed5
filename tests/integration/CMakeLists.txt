# Tests of the services over real Fast DDS: loopback profile, one domain id per test.
function(pilesafe_integration_test name source)
  cmake_parse_arguments(ARG "" "" "LINKS" ${ARGN})
  add_executable(${name} ${source})
  pilesafe_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LINKS} pilesafe::io GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PILESAFE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                                             PILESAFE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)
endfunction()

pilesafe_integration_test(services_test services_test.cc LINKS pilesafe::services pilesafe::support pilesafe::decide pilesafe::sim pilesafe::learn)
pilesafe_integration_test(process_test process_test.cc LINKS pilesafe::services nlohmann_json::nlohmann_json)
add_dependencies(process_test pilesafe pilesafed pilesafe-refiner pilesafe-support pilesafe-decision pilesafe-detector
  pilesafe-driver-kinect pilesafe-driver-sr4000 pilesafe-driver-fotonic pilesafe-driver-sick-lms200 pilesafe-arm-client)
pilesafe_integration_test(large_cloud_test large_cloud_test.cc LINKS pilesafe::services)
pilesafe_integration_test(capture_test capture_test.cc LINKS pilesafe::capture pilesafe::io pilesafe::proto nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(capture_test PRIVATE PILESAFE_NODE_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests/node")
pilesafe_integration_test(lms200_link_test lms200_link_test.cc LINKS pilesafe::lms200)
pilesafe_integration_test(lms200_driver_test lms200_driver_test.cc LINKS pilesafe::driver pilesafe::lms200)
target_sources(lms200_driver_test PRIVATE ${PROJECT_SOURCE_DIR}/drivers/sick_lms200/lms200_source.cc)
pilesafe_integration_test(sim_driver_test sim_driver_test.cc LINKS pilesafe::driver_sim)
pilesafe_integration_test(hostile_input_test hostile_input_test.cc LINKS pilesafe::services)
pilesafe_integration_test(detector_service_test detector_service_test.cc LINKS pilesafe::services pilesafe::sim)
pilesafe_integration_test(supervision_test supervision_test.cc LINKS pilesafe::services)
pilesafe_integration_test(security_test security_test.cc LINKS pilesafe::services)
target_compile_definitions(security_test PRIVATE PILESAFE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pilesafe_integration_test(fault_test fault_test.cc LINKS pilesafe::services)
# The clock step: libfaketime's preload (Debian libfaketime), found here so the test names it when absent.
find_file(PILESAFE_FAKETIME_LIBRARY libfaketimeMT.so.1 PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/faketime
          NO_DEFAULT_PATH)
target_compile_definitions(fault_test PRIVATE PILESAFE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                              PILESAFE_FAKETIME_LIBRARY="${PILESAFE_FAKETIME_LIBRARY}")
add_dependencies(fault_test pilesafed pilesafe-refiner pilesafe-support pilesafe-decision pilesafe-driver-kinect)
