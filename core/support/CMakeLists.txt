pilesafe_module(support
  SOURCES act.cc statics.cc support_analyzer.cc
  PUBLIC_LINKS pilesafe::contact
  PRIVATE_LINKS pilesafe::collision NLopt::nlopt fmt::fmt)
