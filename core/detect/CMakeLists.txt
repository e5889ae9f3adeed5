pilesafe_module(detect
  SOURCES detector.cc
  PUBLIC_LINKS pilesafe::scene pilesafe::sensor
  PRIVATE_LINKS pilesafe::geometry fmt::fmt)

# The thesis' FPFH-NDT-PE baseline through PCL: a module of its own, so that PCL's features and
# registration reach this one source file and the programs that compare detectors.
pilesafe_module(fpfh_ndt
  SOURCES fpfh_ndt.cc
  PUBLIC_LINKS pilesafe::detect
  PRIVATE_LINKS pilesafe::geometry PkgConfig::PCL_REGISTRATION fmt::fmt)
# GCC 12 warns of a 16-byte load in PCL's own SVD transform estimation (SSE on an Eigen
# Vector3f, transformation_estimation_svd.hpp), which this file instantiates.
set_source_files_properties(fpfh_ndt.cc PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
