pilesafe_module(collision
  SOURCES sat.cc broad_phase.cc overlapping_pairs.cc
  PUBLIC_LINKS pilesafe::geometry)
# Square roots of sums of squares, never negative: without errno to set, the loops vectorise.
set_source_files_properties(sat.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
