# The layout check (cmake/format.sh --check, clang-format from Debian), and proof that it
# catches a misformatted file.
add_test(NAME format.tree_is_formatted COMMAND ${PROJECT_SOURCE_DIR}/cmake/format.sh --check)
add_test(NAME format.rejects_unformatted_file
         COMMAND bash -c "cp '${PROJECT_SOURCE_DIR}/tests/data/unformatted_cc.txt' \"$0\"/unformatted.cc && ! '${PROJECT_SOURCE_DIR}/cmake/format.sh' --check \"$0\"/unformatted.cc"
                 ${CMAKE_CURRENT_BINARY_DIR})
