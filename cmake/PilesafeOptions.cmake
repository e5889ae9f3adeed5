# Compiler options shared by every pilesafe target.

find_program(PILESAFE_CCACHE ccache)
if(PILESAFE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PILESAFE_CCACHE})
endif()

# pilesafe_target_defaults(<target>): warnings and the include root for our own sources.
function(pilesafe_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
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
