#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/learn/pair_features.h"

namespace pilesafe {

/// The classifiers of SUPP(X, Y) with probability outputs (thesis §5.3.1).
enum class ClassifierKind {
  /// Random forest, XGBoost's (200 trees by default, the thesis' best). XGBoost's forest
  /// averages the trees' leaf values (log-odds) and maps the mean through the logistic
  /// function, rather than counting the trees' votes as thesis Eq. 5.9 does. Trees start
  /// from the training set's share of supporting pairs (XGBoost's base_score).
  kRandomForest,
  /// Gradient-boosted trees, XGBoost's.
  kBoostedTrees,
  /// RBF support-vector machine, LibSVM's, with Platt-scaled probabilities (thesis Eq. 5.6);
  /// features standardised with the training set's mean and deviation.
  kSvm,
};
std::string_view ClassifierName(ClassifierKind kind);  ///< "random_forest", "boosted_trees", "svm"
/// @throws InputError naming the three for anything else (also accepts rf, gbt).
ClassifierKind ClassifierByName(std::string_view name);

struct TrainingOptions {
  ClassifierKind kind = ClassifierKind::kRandomForest;
  int trees = 200;         ///< forest size, or boosting rounds
  int max_depth = 10;      ///< trees' depth (forest); boosted trees use min(max_depth, 6)
  double svm_c = 1.0;      ///< LibSVM's C
  double svm_gamma = 0.0;  ///< RBF γ on standardised features; 0 means 1 / feature count
  int threads = 2;
  std::uint64_t seed = 1;
};

/// One labelled ordered pair.
struct LabelledPair {
  PairFeatureVector features{};
  bool supports = false;  ///< SUPP(X, Y) by the cascade of the complete pile
};

/// A trained classifier with the feature definition it was trained on.
///
/// A model file (JSON) holds the format and version, the feature definition (name, count,
/// σ, d, cutoff), the classifier kind, a description of its training data, and the
/// classifier itself (XGBoost's UBJSON or LibSVM's text model, base64-encoded). Loading
/// refuses a file of another format, version or feature definition with a message that
/// says what it is and what pilesafe expects.
class SupportClassifier {
 public:
  static constexpr std::string_view kFormat = "pilesafe-support-model";
  static constexpr int kVersion = 1;

  /// @throws InputError when there are no pairs, or only one class.
  static SupportClassifier Train(const std::vector<LabelledPair>& pairs, const FeatureParameters& features,
                                 const TrainingOptions& options, std::string description = {});
  /// @throws InputError naming the file and what is wrong with it.
  static SupportClassifier Load(const std::filesystem::path& path);
  /// @throws InputError when the file cannot be written.
  void Save(const std::filesystem::path& path) const;

  SupportClassifier(SupportClassifier&&) noexcept;
  SupportClassifier& operator=(SupportClassifier&&) noexcept;
  ~SupportClassifier();

  ClassifierKind kind() const;
  /// The feature parameters the model was trained with: features to predict from must be
  /// computed with these.
  const FeatureParameters& features() const;
  const std::string& description() const;

  /// P(SUPP(X, Y)) per feature vector. Thread-compatible (one caller at a time).
  std::vector<double> Predict(const std::vector<PairFeatureVector>& features) const;

 private:
  struct Impl;
  explicit SupportClassifier(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pilesafe
