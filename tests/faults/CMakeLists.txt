# Faults that need namespaces of their own (docs/testing.md, "Faults").
add_test(NAME faults.record_on_a_full_disk
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_full_disk_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
