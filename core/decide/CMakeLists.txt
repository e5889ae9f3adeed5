pilesafe_module(decide
  SOURCES cso_decision.cc
  PUBLIC_LINKS pilesafe::support)
