pilesafe_module(metrics
  SOURCES metrics.cc
  PUBLIC_LINKS Eigen3::Eigen)
