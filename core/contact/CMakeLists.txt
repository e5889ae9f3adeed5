pilesafe_module(contact
  SOURCES contact.cc
  PUBLIC_LINKS pilesafe::geometry
  PRIVATE_LINKS pilesafe::collision)
