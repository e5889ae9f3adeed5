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

# pilesafe_target_defaults(<target>): warnings and the include roots for our own sources and
# the generated version header.
function(pilesafe_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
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
