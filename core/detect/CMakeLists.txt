pilesafe_module(detect
  SOURCES detector.cc
  PUBLIC_LINKS pilesafe::scene pilesafe::sensor
  PRIVATE_LINKS pilesafe::geometry fmt::fmt)
