pilesafe_module(support
  SOURCES act.cc statics.cc
  PUBLIC_LINKS pilesafe::contact
  PRIVATE_LINKS NLopt::nlopt)
