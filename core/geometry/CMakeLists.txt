pilesafe_module(geometry
  SOURCES shape.cc convex_polyhedron.cc bodies.cc
  PUBLIC_LINKS pilesafe::common Eigen3::Eigen
  PRIVATE_LINKS PkgConfig::BULLET fmt::fmt)
