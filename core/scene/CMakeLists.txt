pilesafe_module(scene
  SOURCES scene.cc scene_file.cc container.cc
  PUBLIC_LINKS pilesafe::geometry
  PRIVATE_LINKS fmt::fmt)
