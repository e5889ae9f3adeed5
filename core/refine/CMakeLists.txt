pilesafe_module(refine
  SOURCES refiner.cc
  PUBLIC_LINKS pilesafe::geometry
  PRIVATE_LINKS pilesafe::collision)
