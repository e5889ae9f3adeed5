pilesafe_module(pipeline
  SOURCES pipeline.cc
  PUBLIC_LINKS pilesafe::scene pilesafe::contact pilesafe::refine pilesafe::physics pilesafe::decide pilesafe::learn
  PRIVATE_LINKS pilesafe::support fmt::fmt)
