#pragma once

#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

/// The figures the evaluations report (docs/evaluation/), computed in one tested place.
namespace pilesafe::metrics {

/// The arithmetic mean; 0 for no values.
double Mean(const std::vector<double>& values);

/// The median (the mean of the two middle values for an even count); NaN for no values.
double Median(std::vector<double> values);

/// The nearest-rank percentile: the smallest value with at least a fraction `p` (0..1) of the
/// values at or below it; 0 for no values.
double Percentile(std::vector<double> values, double p);

/// The Wilson score interval of a rate of `successes` in `trials` at the normal quantile `z`
/// (1.96: 95 %): {lower, upper}, {0, 1} for no trials.
std::pair<double, double> WilsonInterval(long successes, long trials, double z = 1.96);

/// The entropy of a yes/no prediction with probability `p`, bits (0 at p = 0 or 1, 1 at 0.5).
double BinaryEntropy(double p);

/// Pose error reduction (thesis Eqs. 4.3–4.5, translations only): (Σ‖detected − truth‖ −
/// Σ‖refined − truth‖) / Σ‖detected − truth‖ over the objects; 1 when refinement found the
/// truth, 0 when it did nothing, negative when it made things worse; nothing when the detection
/// was exact. The three lists are of the same objects in the same order.
std::optional<double> PoseErrorReduction(const std::vector<Eigen::Vector3d>& detected_W,
                                         const std::vector<Eigen::Vector3d>& refined_W,
                                         const std::vector<Eigen::Vector3d>& truth_W);

/// Confusion counts of a binary classifier; a probability ≥ 0.5 predicts "yes".
struct BinaryScore {
  long tp = 0, fp = 0, tn = 0, fn = 0;
  void Add(double probability, bool truth);
  void Add(const BinaryScore& other);
  long total() const { return tp + fp + tn + fn; }
  double success() const;  ///< (TP + TN) / all
  double tpr() const;      ///< TP / (TP + FN)
  double fpr() const;      ///< FP / (FP + TN)
  double ber() const;      ///< balanced error rate, thesis Eq. 5.30: (FN/(TP+FN) + FP/(FP+TN)) / 2
};

}  // namespace pilesafe::metrics
