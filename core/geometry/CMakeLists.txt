pilesafe_module(geometry
  SOURCES shape.cc convex_polyhedron.cc bodies.cc
  PUBLIC_LINKS pilesafe::common Eigen3::Eigen
  PRIVATE_LINKS PkgConfig::BULLET fmt::fmt)
# The bound loops take square roots of sums of squares, never negative: without errno to set,
# the compiler vectorises them.
set_source_files_properties(convex_polyhedron.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
