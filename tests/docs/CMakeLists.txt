# The docs name only commands, options and files that exist (tests/docs/docs_test.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs.commands_options_and_links_exist
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
