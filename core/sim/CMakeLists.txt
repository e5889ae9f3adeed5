pilesafe_module(sim
  SOURCES physics_world.cc ring_hull_shape.cc container.cc removal_oracle.cc pile_generator.cc pose_noise.cc simulated_cell.cc range_sensor.cc detection.cc
  PUBLIC_LINKS pilesafe::scene
  PRIVATE_LINKS pilesafe::collision PkgConfig::BULLET fmt::fmt)
