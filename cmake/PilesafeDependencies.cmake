# Every dependency comes from a Debian 12 package; cmake/setup.sh installs them.
# Bullet is found through pkg-config: its CMake config in Debian 12 is broken (a relative include dir, a library it does not ship).

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(fmt REQUIRED)
find_package(NLopt REQUIRED)  # the C library's config; nlopt.hpp is a header-only wrapper over it
find_package(Protobuf REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)  # Fast DDS 2.9; targets fastrtps, fastcdr
find_package(mujoco 2.2 REQUIRED)  # the second physics engine of the removal oracle (core/sim)
find_package(PkgConfig REQUIRED)
# Double precision Bullet, to match the double geometry. Its CMake config is broken on Debian.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# PCL's CMake config drags VTK's, which fails without MPI installed; pkg-config gives
# pcl_io alone (with its OpenNI dependencies).
pkg_check_modules(PCL_IO REQUIRED IMPORTED_TARGET pcl_io)
# FPFH, SAC-IA and NDT: the thesis' detector (core/detect/fpfh_ndt.cc) only.
pkg_check_modules(PCL_REGISTRATION REQUIRED IMPORTED_TARGET pcl_registration pcl_features pcl_filters)
# libsystemd: sd_notify for Type=notify units and their watchdog.
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# libfreenect: the Kinect driver's device backend only.
pkg_check_modules(FREENECT REQUIRED IMPORTED_TARGET libfreenect)

# XGBoost's Debian config points at /usr/bin/xgboost, which libxgboost-dev does not ship, and
# LibSVM ships no config: imported targets from the library and its header (C APIs only).
function(pilesafe_imported_library target library header)
  find_library(${target}_LIBRARY ${library} REQUIRED)
  find_path(${target}_INCLUDE_DIR ${header} REQUIRED)
  add_library(pilesafe_deps::${target} UNKNOWN IMPORTED)
  set_target_properties(pilesafe_deps::${target} PROPERTIES
    IMPORTED_LOCATION "${${target}_LIBRARY}" INTERFACE_INCLUDE_DIRECTORIES "${${target}_INCLUDE_DIR}")
endfunction()
pilesafe_imported_library(xgboost xgboost xgboost/c_api.h)
pilesafe_imported_library(libsvm svm libsvm/svm.h)

if(PILESAFE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(PILESAFE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
