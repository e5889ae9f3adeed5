# The production path is free of the simulator (cmake/check_layering.cmake, cmake/PilesafeLayering.cmake).
add_test(NAME layering.production_sources_include_no_simulator
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
add_test(NAME layering.a_simulator_include_is_refused
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/bad_tree
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/refuses_a_simulator_include.cmake)
