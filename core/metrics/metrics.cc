#include "core/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace pilesafe::metrics {

double Mean(const std::vector<double>& values) {
  return values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double Median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + middle, values.end());
  const double upper = values[middle];
  if (values.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + middle));
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(values.size()));
  return values[static_cast<size_t>(std::max(rank, 1.0)) - 1];
}

std::pair<double, double> WilsonInterval(long successes, long trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double BinaryEntropy(double p) {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p));
}

std::optional<double> PoseErrorReduction(const std::vector<Eigen::Vector3d>& detected_W,
                                         const std::vector<Eigen::Vector3d>& refined_W,
                                         const std::vector<Eigen::Vector3d>& truth_W) {
  double initial = 0.0, refined = 0.0;
  for (size_t i = 0; i < truth_W.size(); ++i) {
    initial += (detected_W[i] - truth_W[i]).norm();
    refined += (refined_W[i] - truth_W[i]).norm();
  }
  if (!(initial > 0.0)) return std::nullopt;
  return (initial - refined) / initial;
}

void BinaryScore::Add(double probability, bool truth) {
  const bool predicted = probability >= 0.5;
  (predicted ? (truth ? tp : fp) : (truth ? fn : tn))++;
}

void BinaryScore::Add(const BinaryScore& o) {
  tp += o.tp;
  fp += o.fp;
  tn += o.tn;
  fn += o.fn;
}

double BinaryScore::success() const { return total() ? double(tp + tn) / total() : 0.0; }
double BinaryScore::tpr() const { return tp + fn ? double(tp) / (tp + fn) : 0.0; }
double BinaryScore::fpr() const { return fp + tn ? double(fp) / (fp + tn) : 0.0; }
double BinaryScore::ber() const { return 0.5 * ((1.0 - tpr()) + fpr()); }

}  // namespace pilesafe::metrics
