# cmake/check_layering.cmake must fail on a service that includes the simulator, naming it.
#   cmake -DSOURCE=<source tree> -DWORK=<scratch folder> -P refuses_a_simulator_include.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
file(WRITE ${WORK}/services/decision/bad.cc "#include \"core/sim/pile_generator.h\"\n")
file(WRITE ${WORK}/services/decision/good.cc "#include \"core/pipeline/pipeline.h\"\n")
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${WORK} -P ${SOURCE}/cmake/check_layering.cmake
                RESULT_VARIABLE result ERROR_VARIABLE error)
file(REMOVE_RECURSE ${WORK})
if(result EQUAL 0)
  message(FATAL_ERROR "the check passed a service that includes core/sim/")
endif()
if(NOT error MATCHES "services/decision/bad.cc: #include \"core/sim/pile_generator.h\"")
  message(FATAL_ERROR "the check failed without naming the file and its include:\n${error}")
endif()
if(error MATCHES "good.cc")
  message(FATAL_ERROR "the check named a file that includes no simulator:\n${error}")
endif()
