pilesafe_module(io
  SOURCES scene_io.cc pcd_io.cc
  PUBLIC_LINKS pilesafe::scene
  PRIVATE_LINKS pilesafe::proto fmt::fmt)
