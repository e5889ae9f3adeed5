# One process per sensor; they share the driver framework and its simulated backend.
add_library(pilesafe_driver STATIC common/sensor_driver.cc)
add_library(pilesafe::driver ALIAS pilesafe_driver)
pilesafe_target_defaults(pilesafe_driver)
target_link_libraries(pilesafe_driver PUBLIC pilesafe::service_common pilesafe::sim PRIVATE pilesafe::io pilesafe::proto fmt::fmt)

foreach(sensor kinect sr4000 fotonic sick_lms200)
  string(REPLACE "_" "-" executable pilesafe-driver-${sensor})
  add_executable(${executable} ${sensor}/main.cc)
  pilesafe_target_defaults(${executable})
  target_link_libraries(${executable} PRIVATE pilesafe::driver)
endforeach()

# The LMS2xx serial protocol, the LMS-200 serial link, and an emulator of the sensor on a pty.
add_library(pilesafe_lms200 STATIC sick_lms200/lms2xx_protocol.cc sick_lms200/lms200_link.cc
                                   sick_lms200/lms200_emulator.cc sick_lms200/tilt_assembly.cc)
add_library(pilesafe::lms200 ALIAS pilesafe_lms200)
pilesafe_target_defaults(pilesafe_lms200)
target_link_libraries(pilesafe_lms200 PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)

# The Kinect's depth images to points (the device backend's conversion; libfreenect not yet).
add_library(pilesafe_kinect_depth STATIC kinect/depth_to_points.cc)
add_library(pilesafe::kinect_depth ALIAS pilesafe_kinect_depth)
pilesafe_target_defaults(pilesafe_kinect_depth)
target_link_libraries(pilesafe_kinect_depth PUBLIC Eigen3::Eigen)
