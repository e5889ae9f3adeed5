# The production path links no simulator (docs/design.md, "Layers"), checked when the build is
# configured: the link closure of every service, driver framework and device backend target
# holds neither pilesafe_sim (pile generation, the removal oracle, the simulated cell, ray
# casting) nor pilesafe_learn_data (training data from simulated piles). Their sources are
# checked by cmake/check_layering.cmake. Bullet's dynamics is linked on purpose: refinement of
# noisy detections is a bounded physics settle (core/physics, docs/decisions/0001).
function(pilesafe_link_closure target out)
  set(seen "")
  set(stack ${target})
  while(stack)
    list(POP_FRONT stack current)
    if(NOT TARGET ${current})
      continue()
    endif()
    get_target_property(real ${current} ALIASED_TARGET)
    if(real)
      set(current ${real})
    endif()
    if(current IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${current})
    get_target_property(libraries ${current} LINK_LIBRARIES)
    get_target_property(interface ${current} INTERFACE_LINK_LIBRARIES)
    foreach(library IN LISTS libraries interface)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" library "${library}")
      if(library AND TARGET ${library})
        list(APPEND stack ${library})
      endif()
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

set(pilesafe_production_targets
  pilesafed pilesafe-detector pilesafe-refiner pilesafe-support pilesafe-decision pilesafe-arm-client
  pilesafe_services pilesafe_service_common pilesafe_capture pilesafe_pipeline pilesafe_learn pilesafe_detect
  pilesafe_driver pilesafe_depth pilesafe_lms200)
foreach(target IN LISTS pilesafe_production_targets)
  pilesafe_link_closure(${target} closure)
  foreach(forbidden pilesafe_sim pilesafe_learn_data)
    if(forbidden IN_LIST closure)
      message(FATAL_ERROR "${target} links ${forbidden}: the production path must not link the simulator "
                          "(cmake/PilesafeLayering.cmake)")
    endif()
  endforeach()
endforeach()

execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake
                RESULT_VARIABLE layering_result)
if(NOT layering_result EQUAL 0)
  message(FATAL_ERROR "cmake/check_layering.cmake failed")
endif()
