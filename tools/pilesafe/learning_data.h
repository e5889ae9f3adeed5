#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/learn/pair_features.h"
#include "core/learn/support_classifier.h"
#include "core/learn/support_dataset.h"
#include "core/metrics/metrics.h"

namespace pilesafe::cli {

/// A file of labelled pairs as `pilesafe dataset` writes it: a comment line with the
/// feature definition and how the pairs were made, a CSV header, one row per ordered pair
/// (pile seed, subset, ids of X and Y, the 20 features, supports 0/1).
struct PairFile {
  std::string kind;
  FeatureParameters features;
  std::vector<std::uint64_t> pile;  ///< per row: the seed of its pile (folds group by pile)
  std::vector<LabelledPair> pairs;
};

/// Appends one pile's pairs. @pre `out` was started with WritePairFileHeader.
void WritePairFileHeader(std::ostream& out, const std::string& kind, const FeatureParameters& features,
                         const PairDatasetOptions& options, int objects);
void WritePairRows(std::ostream& out, std::uint64_t pile_seed, const Scene& pile,
                   const std::vector<PileSample>& samples);

/// @throws InputError naming the file and line of what is wrong: another feature definition,
/// a wrong column count, a value that is not a number.
PairFile ReadPairFile(const std::filesystem::path& path);

/// A generated pile (kind, objects, seed) and a Kinect scan of it from the default mounting,
/// with the same seed: the raw material of the ICSO data sets and evaluations.
struct ScannedPile {
  Scene pile;
  RangeScan scan;
};
ScannedPile GenerateScannedPile(const std::string& kind, int objects, std::uint64_t seed);

/// Confusion counts at the 0.5 threshold, and the thesis' measures.
using metrics::BinaryScore;
/// A score as the reports write it: pairs, positives, success, BER, TPR, FPR and the confusion.
nlohmann::ordered_json ScoreJson(const BinaryScore& score);

/// At most `max` of `pairs` (all when max ≤ 0), drawn at random with `seed`.
std::vector<LabelledPair> Subsample(std::vector<LabelledPair> pairs, int max, std::uint64_t seed);

/// The classifier's confusion counts on `test`.
BinaryScore ScoreOn(const SupportClassifier& classifier, const std::vector<LabelledPair>& test);

/// k-fold cross-validation grouped by pile (pairs of one pile never sit on both sides).
/// `max_train` > 0 subsamples each training side (seeded), e.g. for the SVM.
BinaryScore CrossValidate(const PairFile& data, const TrainingOptions& options, int folds, int max_train);

/// Pile → fold: a hash of the seed, so folds are stable when piles are added.
int FoldOf(std::uint64_t pile_seed, int folds);

}  // namespace pilesafe::cli
