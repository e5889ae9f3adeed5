# Benchmarks: run by hand (not by ctest); figures go to docs/evaluation/.
add_executable(sat_bench sat_bench.cc)
pilesafe_target_defaults(sat_bench)
target_link_libraries(sat_bench PRIVATE pilesafe::collision fcl fmt::fmt benchmark::benchmark)

add_executable(pipeline_bench pipeline_bench.cc)
pilesafe_target_defaults(pipeline_bench)
target_link_libraries(pipeline_bench PRIVATE pilesafe::services fmt::fmt benchmark::benchmark)
target_compile_definitions(pipeline_bench PRIVATE PILESAFE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(icso_bench icso_bench.cc)
pilesafe_target_defaults(icso_bench)
target_link_libraries(icso_bench PRIVATE pilesafe::decide pilesafe::learn benchmark::benchmark)

add_executable(capture_bench capture_bench.cc)
pilesafe_target_defaults(capture_bench)
target_link_libraries(capture_bench PRIVATE pilesafe::capture fmt::fmt benchmark::benchmark)

add_executable(support_bench support_bench.cc)
pilesafe_target_defaults(support_bench)
target_link_libraries(support_bench PRIVATE pilesafe::decide pilesafe::sim pilesafe::io benchmark::benchmark)
target_compile_definitions(support_bench PRIVATE PILESAFE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

add_executable(driver_bench driver_bench.cc)
pilesafe_target_defaults(driver_bench)
target_link_libraries(driver_bench PRIVATE pilesafe::driver_sim pilesafe::sim pilesafe::io fmt::fmt benchmark::benchmark)

add_executable(refine_bench refine_bench.cc)
pilesafe_target_defaults(refine_bench)
target_link_libraries(refine_bench PRIVATE pilesafe::refine pilesafe::sim benchmark::benchmark)
