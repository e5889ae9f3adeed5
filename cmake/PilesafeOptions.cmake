# Compiler options shared by every pilesafe target.

find_program(PILESAFE_CCACHE ccache)
if(PILESAFE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PILESAFE_CCACHE})
endif()

# The version every program reports (--version, the start-up log line, Health): the
# project's version, with `git describe` of the tree when it is a git checkout. Taken at
# configure time: reconfigure to refresh it.
set(PILESAFE_VERSION_STRING ${PROJECT_VERSION})
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE pilesafe_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                  RESULT_VARIABLE pilesafe_describe_result)
  if(pilesafe_describe_result EQUAL 0 AND pilesafe_describe)
    set(PILESAFE_VERSION_STRING "${PROJECT_VERSION} (${pilesafe_describe})")
  endif()
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/pilesafe_version.h.in ${PROJECT_BINARY_DIR}/generated/pilesafe_version.h)

# No path of the source tree in the programs: __FILE__ (assertions, logs) is relative to it.
add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}/=)

# Sanitizers (docs/testing.md, "Sanitizers"), for every target of the build: "address"
# (AddressSanitizer with LeakSanitizer, and UndefinedBehaviorSanitizer; any report fails) or
# "thread" (ThreadSanitizer). PILESAFE_FUZZ builds the libFuzzer targets of tests/fuzz with
# clang, every target instrumented for coverage under "address".
set(PILESAFE_SANITIZE "" CACHE STRING "Sanitizers for every target: address, thread or empty")
option(PILESAFE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; implies PILESAFE_SANITIZE=address)" OFF)
if(PILESAFE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PILESAFE_FUZZ needs clang (libFuzzer): configure with the fuzz preset")
  endif()
  set(PILESAFE_SANITIZE address CACHE STRING "" FORCE)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(PILESAFE_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Eigen allocates as the uninstrumented PCL frees (tests/sanitizers/README.md).
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
elseif(PILESAFE_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT PILESAFE_SANITIZE STREQUAL "")
  message(FATAL_ERROR "PILESAFE_SANITIZE is \"${PILESAFE_SANITIZE}\": address, thread or empty")
endif()
if(NOT PILESAFE_SANITIZE STREQUAL "")
  # Tests are listed when ctest runs, under the test preset's sanitizer options and
  # suppressions (tests/sanitizers), not while building, where a third-party report would fail
  # the build.
  set(CMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE PRE_TEST)
endif()

# pilesafe_target_defaults(<target>): warnings and the include roots for our own sources and
# the generated version header. Option structs are built with designated initialisers that
# name only what differs from the defaults, each default being defined once in the struct;
# -Wmissing-field-initializers would flag every such use.
function(pilesafe_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
endfunction()

# pilesafe_module(<name> SOURCES ... [PUBLIC_LINKS ...] [PRIVATE_LINKS ...])
# Declares the core/ module library pilesafe_<name> with alias pilesafe::<name>.
function(pilesafe_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LINKS;PRIVATE_LINKS" ${ARGN})
  add_library(pilesafe_${name} STATIC ${ARG_SOURCES})
  add_library(pilesafe::${name} ALIAS pilesafe_${name})
  pilesafe_target_defaults(pilesafe_${name})
  target_link_libraries(pilesafe_${name} PUBLIC ${ARG_PUBLIC_LINKS} PRIVATE ${ARG_PRIVATE_LINKS})
endfunction()
