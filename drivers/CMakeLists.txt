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
