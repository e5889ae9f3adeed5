// The evaluations' figures on values whose answer is known by hand.
#include "core/metrics/metrics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace pilesafe::metrics {
namespace {

TEST(MetricsTest, MeanMedianAndPercentile) {
  EXPECT_EQ(Mean({}), 0.0);
  EXPECT_DOUBLE_EQ(Mean({1, 2, 6}), 3.0);
  EXPECT_TRUE(std::isnan(Median({})));
  EXPECT_EQ(Median({5, 1, 3}), 3.0);
  EXPECT_EQ(Median({4, 1, 3, 2}), 2.5) << "the mean of the two middle values";
  const std::vector<double> ten = {10, 1, 9, 2, 8, 3, 7, 4, 6, 5};
  EXPECT_EQ(Percentile(ten, 0.5), 5.0);
  EXPECT_EQ(Percentile(ten, 0.99), 10.0);
  EXPECT_EQ(Percentile(ten, 0.0), 1.0);
  EXPECT_EQ(Percentile({}, 0.5), 0.0);
}

// Rates quoted in docs/evaluation: 4 of 159 (95 % upper bound 6.3 %), 18 of 2,380 (1.2 %).
TEST(MetricsTest, WilsonIntervalsOfQuotedRates) {
  const auto [low, high] = WilsonInterval(4, 159);
  EXPECT_NEAR(high, 0.063, 0.0005);
  EXPECT_GT(low, 0.0);
  EXPECT_LT(low, 4.0 / 159);
  EXPECT_NEAR(WilsonInterval(18, 2380).second, 0.012, 0.0005);
  const auto [zero_low, zero_high] = WilsonInterval(0, 20);
  EXPECT_EQ(zero_low, 0.0);
  EXPECT_NEAR(zero_high, 0.161, 0.001) << "none in 20 still allows 16 %";
  EXPECT_EQ(WilsonInterval(0, 0), std::make_pair(0.0, 1.0));
}

TEST(MetricsTest, BinaryEntropyInBits) {
  EXPECT_EQ(BinaryEntropy(0.0), 0.0);
  EXPECT_EQ(BinaryEntropy(1.0), 0.0);
  EXPECT_DOUBLE_EQ(BinaryEntropy(0.5), 1.0);
  EXPECT_NEAR(BinaryEntropy(0.1), 0.469, 0.001);
}

TEST(MetricsTest, PoseErrorReduction) {
  const std::vector<Eigen::Vector3d> truth = {{0, 0, 0}, {1, 0, 0}};
  const std::vector<Eigen::Vector3d> detected = {{0.1, 0, 0}, {1, 0.1, 0}};
  EXPECT_DOUBLE_EQ(*PoseErrorReduction(detected, truth, truth), 1.0) << "refined to the truth";
  EXPECT_DOUBLE_EQ(*PoseErrorReduction(detected, detected, truth), 0.0) << "nothing done";
  const std::vector<Eigen::Vector3d> worse = {{0.2, 0, 0}, {1, 0.2, 0}};
  EXPECT_DOUBLE_EQ(*PoseErrorReduction(detected, worse, truth), -1.0);
  EXPECT_FALSE(PoseErrorReduction(truth, detected, truth)) << "an exact detection has nothing to reduce";
}

TEST(MetricsTest, BinaryScoreCountsAndRates) {
  BinaryScore score;
  score.Add(0.9, true);   // TP
  score.Add(0.6, false);  // FP
  score.Add(0.2, false);  // TN
  score.Add(0.4, true);   // FN
  score.Add(0.5, true);   // TP: 0.5 predicts yes
  EXPECT_EQ(score.tp, 2);
  EXPECT_EQ(score.fp, 1);
  EXPECT_EQ(score.tn, 1);
  EXPECT_EQ(score.fn, 1);
  EXPECT_DOUBLE_EQ(score.success(), 3.0 / 5);
  EXPECT_DOUBLE_EQ(score.tpr(), 2.0 / 3);
  EXPECT_DOUBLE_EQ(score.fpr(), 1.0 / 2);
  EXPECT_DOUBLE_EQ(score.ber(), 0.5 * (1.0 / 3 + 1.0 / 2));
  BinaryScore sum;
  sum.Add(score);
  sum.Add(score);
  EXPECT_EQ(sum.total(), 10);
  EXPECT_DOUBLE_EQ(sum.ber(), score.ber());
}

}  // namespace
}  // namespace pilesafe::metrics
