pilesafe_module(sensor
  SOURCES sensor_model.cc
  PUBLIC_LINKS pilesafe::geometry Eigen3::Eigen
  PRIVATE_LINKS fmt::fmt)
