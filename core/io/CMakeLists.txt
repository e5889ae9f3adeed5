pilesafe_module(io
  SOURCES scene_io.cc json_structure.cc mcap_writer.cc
  PUBLIC_LINKS pilesafe::scene
  PRIVATE_LINKS pilesafe::proto fmt::fmt nlohmann_json::nlohmann_json)

# PCD files through PCL: a module of its own, so that only the programs that read or write
# clouds link PCL, and PCL's headers reach this one source file.
pilesafe_module(pcd
  SOURCES pcd_io.cc
  PUBLIC_LINKS pilesafe::geometry
  PRIVATE_LINKS PkgConfig::PCL_IO fmt::fmt)
