# One process per sensor; they share the driver framework (the simulated backend, health,
# reconnection with back-off) and each adds its device backend.

# The LMS2xx serial protocol, serial lines, the LMS-200 link, the tilt actuator's angle stream,
# their emulators on ptys, and sweep assembly.
add_library(pilesafe_lms200 STATIC sick_lms200/lms2xx_protocol.cc sick_lms200/serial_port.cc sick_lms200/lms200_link.cc
                                   sick_lms200/lms200_emulator.cc sick_lms200/tilt_stream.cc sick_lms200/tilt_assembly.cc)
add_library(pilesafe::lms200 ALIAS pilesafe_lms200)
pilesafe_target_defaults(pilesafe_lms200)
target_link_libraries(pilesafe_lms200 PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)

# Depth images and time-of-flight frames to points, vendor SDKs loaded at run time.
add_library(pilesafe_depth STATIC kinect/depth_to_points.cc common/tof_frame.cc common/vendor_library.cc)
add_library(pilesafe::depth ALIAS pilesafe_depth)
pilesafe_target_defaults(pilesafe_depth)
target_link_libraries(pilesafe_depth PUBLIC Eigen3::Eigen PRIVATE fmt::fmt ${CMAKE_DL_LIBS})

add_library(pilesafe_driver STATIC common/sensor_driver.cc)
add_library(pilesafe::driver ALIAS pilesafe_driver)
pilesafe_target_defaults(pilesafe_driver)
target_link_libraries(pilesafe_driver PUBLIC pilesafe::service_common pilesafe::sensor pilesafe::depth
                                      PRIVATE pilesafe::lms200 pilesafe::proto fmt::fmt)

# The simulated backend ("backend": "sim"), the only part of the drivers that links the simulator.
add_library(pilesafe_driver_sim STATIC common/sim_source.cc)
add_library(pilesafe::driver_sim ALIAS pilesafe_driver_sim)
pilesafe_target_defaults(pilesafe_driver_sim)
target_link_libraries(pilesafe_driver_sim PUBLIC pilesafe::driver PRIVATE pilesafe::sim pilesafe::io fmt::fmt)

add_executable(pilesafe-driver-kinect kinect/main.cc kinect/kinect_source.cc)
target_link_libraries(pilesafe-driver-kinect PRIVATE pilesafe::driver PkgConfig::FREENECT fmt::fmt)
add_executable(pilesafe-driver-sr4000 sr4000/main.cc sr4000/sr4000_source.cc)
target_link_libraries(pilesafe-driver-sr4000 PRIVATE pilesafe::driver fmt::fmt)
add_executable(pilesafe-driver-fotonic fotonic/main.cc fotonic/fotonic_source.cc)
target_link_libraries(pilesafe-driver-fotonic PRIVATE pilesafe::driver fmt::fmt)
add_executable(pilesafe-driver-sick-lms200 sick_lms200/main.cc sick_lms200/lms200_source.cc)
target_link_libraries(pilesafe-driver-sick-lms200 PRIVATE pilesafe::driver pilesafe::lms200 fmt::fmt)
foreach(driver kinect sr4000 fotonic sick-lms200)
  pilesafe_target_defaults(pilesafe-driver-${driver})
  target_link_libraries(pilesafe-driver-${driver} PRIVATE pilesafe::driver_sim)
endforeach()
