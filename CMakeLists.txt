cmake_minimum_required(VERSION 3.25)
project(pilesafe VERSION 0.1.0 DESCRIPTION "Safe object extraction from piles" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PILESAFE_BUILD_TESTS "Build the unit, integration and system tests" ON)
option(PILESAFE_BUILD_BENCH "Build the Google Benchmark programs in tests/bench" ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(PilesafeOptions)
include(PilesafeDependencies)

add_subdirectory(idl)
add_subdirectory(core)
add_subdirectory(services)
add_subdirectory(drivers)
add_subdirectory(tools)

if(PILESAFE_BUILD_TESTS OR PILESAFE_BUILD_BENCH)
  enable_testing()
  add_subdirectory(tests)
endif()
