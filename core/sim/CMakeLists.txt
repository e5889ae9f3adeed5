pilesafe_module(sim
  SOURCES removal_oracle.cc pile_generator.cc pose_noise.cc simulated_cell.cc range_sensor.cc detection.cc
  PUBLIC_LINKS pilesafe::scene pilesafe::sensor pilesafe::physics
  PRIVATE_LINKS pilesafe::collision PkgConfig::BULLET fmt::fmt)
