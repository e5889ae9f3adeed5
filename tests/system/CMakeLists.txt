add_executable(cli_test cli_test.cc)
pilesafe_target_defaults(cli_test)
target_link_libraries(cli_test PRIVATE pilesafe::io nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(cli_test PRIVATE
  PILESAFE_CLI="$<TARGET_FILE:pilesafe>"
  PILESAFE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  PILESAFE_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(cli_test pilesafe)
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60)
# pilesafe web in headless Chromium (tests/node/web_page.cjs); its screenshot: web_page.png.
add_test(NAME system.web_page COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web_page_test.sh ${PROJECT_BINARY_DIR}
                                      ${PROJECT_SOURCE_DIR})
set_tests_properties(system.web_page PROPERTIES TIMEOUT 120)
