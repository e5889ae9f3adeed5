pilesafe_module(physics
  SOURCES physics_world.cc ring_hull_shape.cc settle.cc
  PUBLIC_LINKS pilesafe::scene
  PRIVATE_LINKS pilesafe::geometry PkgConfig::BULLET fmt::fmt)
