pilesafe_module(learn
  SOURCES pair_features.cc support_classifier.cc support_dataset.cc icso_decider.cc
  PUBLIC_LINKS pilesafe::geometry pilesafe::scene pilesafe::sim pilesafe::decide Eigen3::Eigen
  PRIVATE_LINKS pilesafe::support pilesafe::data_dir pilesafe_deps::xgboost pilesafe_deps::libsvm nlohmann_json::nlohmann_json fmt::fmt)
