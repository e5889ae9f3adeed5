# Pair features, the support classifiers and ICSO's inference: what the services need.
pilesafe_module(learn
  SOURCES pair_features.cc support_classifier.cc icso_decider.cc
  PUBLIC_LINKS pilesafe::geometry pilesafe::scene pilesafe::decide Eigen3::Eigen
  PRIVATE_LINKS pilesafe::support pilesafe::data_dir pilesafe_deps::xgboost pilesafe_deps::libsvm nlohmann_json::nlohmann_json fmt::fmt)

# Training data from simulated piles (research only: it needs the simulator).
pilesafe_module(learn_data
  SOURCES support_dataset.cc
  PUBLIC_LINKS pilesafe::learn pilesafe::sim
  PRIVATE_LINKS pilesafe::support fmt::fmt)
