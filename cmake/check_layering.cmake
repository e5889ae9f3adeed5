# The production path does not include the simulator (docs/design.md, "Layers"): no source of a
# service, of the driver framework, of a device backend or of the core modules they use
# includes core/sim/ or the research-only training data (core/learn/support_dataset.h).
#
#   cmake -DROOT=<source tree> -P cmake/check_layering.cmake
# Fails naming each file and line that does. Run at configure time and as a test.
cmake_minimum_required(VERSION 3.25)
if(NOT ROOT)
  message(FATAL_ERROR "check_layering: -DROOT=<source tree> is required")
endif()
set(production_dirs services drivers core/pipeline core/learn core/detect core/sensor core/scene core/support
                    core/decide core/refine core/contact core/collision core/geometry core/io core/physics core/common
                    examples)
# The simulated backend of the drivers and the training data are the simulator's side.
set(allowed drivers/common/sim_source.cc drivers/common/sim_source.h core/learn/support_dataset.cc
            core/learn/support_dataset.h)
set(found "")
foreach(dir IN LISTS production_dirs)
  file(GLOB_RECURSE sources RELATIVE ${ROOT} ${ROOT}/${dir}/*.h ${ROOT}/${dir}/*.cc)
  foreach(source IN LISTS sources)
    if(source IN_LIST allowed)
      continue()
    endif()
    file(STRINGS ${ROOT}/${source} lines REGEX "^#include \"(core/sim/|core/learn/support_dataset\\.h)")
    foreach(line IN LISTS lines)
      list(APPEND found "${source}: ${line}")
    endforeach()
  endforeach()
endforeach()
if(found)
  list(JOIN found "\n  " text)
  message(FATAL_ERROR "the production path includes the simulator:\n  ${text}")
endif()
