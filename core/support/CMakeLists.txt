pilesafe_module(support
  SOURCES act.cc
  PUBLIC_LINKS pilesafe::contact)
