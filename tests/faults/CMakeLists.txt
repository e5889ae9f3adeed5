# Faults that need namespaces of their own (docs/testing.md, "Faults").
add_test(NAME faults.record_on_a_full_disk
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_full_disk_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# pilesafe soak for 15 s: every detection decided in time, none stale, pilesafed stops cleanly
# (the command's exit status). The long runs: docs/evaluation/soak.md.
add_test(NAME faults.short_soak
         COMMAND pilesafe soak --config ${CMAKE_CURRENT_SOURCE_DIR}/soak_config.json --minutes 0.25 --interval-s 5)
add_test(NAME faults.network_partition
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/partition_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(faults.network_partition PROPERTIES TIMEOUT 180)
add_test(NAME faults.two_hosts_discovery_server
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/two_hosts_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(faults.two_hosts_discovery_server PROPERTIES TIMEOUT 120)
