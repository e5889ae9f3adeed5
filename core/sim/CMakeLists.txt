pilesafe_module(sim
  SOURCES physics_world.cc container.cc removal_oracle.cc
  PUBLIC_LINKS pilesafe::scene
  PRIVATE_LINKS PkgConfig::BULLET)
