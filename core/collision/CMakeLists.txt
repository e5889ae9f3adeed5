pilesafe_module(collision
  SOURCES sat.cc broad_phase.cc overlapping_pairs.cc
  PUBLIC_LINKS pilesafe::geometry)
