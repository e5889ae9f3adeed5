#include "core/decide/possible_worlds.h"

#include <chrono>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/decide/icso_decision.h"

namespace pilesafe {
namespace {

// Every assignment of the N(N−1) variables, filtered by transitivity: the oracle the
// enumeration is checked against. Bit b of the mask is the b-th off-diagonal (i, j) in
// row-major order.
struct BruteForce {
  Eigen::MatrixXd marginal;
  std::vector<double> p_safe;
  std::int64_t worlds = 0;
};

BruteForce Brute(const Eigen::MatrixXd& p) {
  const int n = static_cast<int>(p.rows());
  std::vector<std::pair<int, int>> vars;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j) vars.emplace_back(i, j);
    }
  }
  BruteForce out{Eigen::MatrixXd::Zero(n, n), std::vector<double>(n, 0.0), 0};
  double total = 0.0;
  for (std::uint64_t mask = 0; mask < (1ull << vars.size()); ++mask) {
    Eigen::MatrixXi s = Eigen::MatrixXi::Zero(n, n);
    double w = 1.0;
    for (size_t b = 0; b < vars.size(); ++b) {
      const auto [i, j] = vars[b];
      s(i, j) = (mask >> b) & 1;
      const double q = std::clamp(p(i, j), kMinProbability, 1.0 - kMinProbability);
      w *= s(i, j) ? q : 1.0 - q;
    }
    bool consistent = true;
    for (int i = 0; i < n && consistent; ++i)
      for (int j = 0; j < n && consistent; ++j)
        for (int k = 0; k < n && consistent; ++k)
          if (i != j && j != k && i != k && s(i, j) && s(j, k) && !s(i, k)) consistent = false;
    if (!consistent) continue;
    ++out.worlds;
    total += w;
    for (int i = 0; i < n; ++i) {
      bool supports = false;
      for (int j = 0; j < n; ++j) {
        if (s(i, j)) {
          out.marginal(i, j) += w;
          supports = true;
        }
      }
      if (!supports) out.p_safe[i] += w;
    }
  }
  out.marginal /= total;
  for (double& x : out.p_safe) x /= total;
  return out;
}

Eigen::MatrixXd RandomProbabilities(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) p(i, j) = u(rng);
  return p;
}

TEST(PossibleWorldsTest, CountsMatchThesisTable52) {
  EXPECT_EQ(CountConsistentWorlds(1), 1);
  EXPECT_EQ(CountConsistentWorlds(2), 4);
  EXPECT_EQ(CountConsistentWorlds(3), 29);
  EXPECT_EQ(CountConsistentWorlds(4), 355);
  EXPECT_EQ(CountConsistentWorlds(5), 6942);
  EXPECT_EQ(CountConsistentWorlds(6), 209527);
}

TEST(PossibleWorldsTest, CountsMatchBruteForceForSmallN) {
  for (int n = 1; n <= 4; ++n) {
    EXPECT_EQ(CountConsistentWorlds(n), Brute(Eigen::MatrixXd::Constant(n, n, 0.5)).worlds) << "N = " << n;
  }
}

TEST(PossibleWorldsTest, MarginalsAndSafetyMatchBruteForce) {
  for (int n = 2; n <= 4; ++n) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const Eigen::MatrixXd p = RandomProbabilities(n, seed);
      const WorldSummary exact = EnumerateWorlds(p);
      const BruteForce brute = Brute(p);
      EXPECT_EQ(exact.worlds, brute.worlds);
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(exact.p_safe[i], brute.p_safe[i], 1e-12);
        double cost = 0.0;
        for (int j = 0; j < n; ++j) {
          EXPECT_NEAR(exact.marginal(i, j), brute.marginal(i, j), 1e-12);
          cost += brute.marginal(i, j);
        }
        EXPECT_NEAR(exact.expected_cost[i], cost, 1e-12);
      }
    }
  }
}

// Three objects, every p = 0.5, by hand: the 29 worlds are equally likely. By type: none (1
// world, 0 relations), one relation (6, 1), one mutual pair (3, 2), one object over the other
// two (3, 2), two onto one (3, 2), a chain (6, 3), a mutual pair over the third (3, 4), the
// third over a mutual pair (3, 4), all mutual (1, 6): 72 relations, 12 per ordered pair, so
// each marginal is 12/29 and each expected cost 24/29. A supports nothing in 12 worlds (none;
// the 4 single relations not from A; B↔C; B or C over the other two; B, C onto A; the 2
// chains ending in A; B↔C over A): p_safe = 12/29.
TEST(PossibleWorldsTest, HandComputedThreeObjects) {
  const WorldSummary w = EnumerateWorlds(Eigen::MatrixXd::Constant(3, 3, 0.5));
  EXPECT_EQ(w.worlds, 29);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(w.expected_cost[k], 24.0 / 29.0, 1e-12);
    EXPECT_NEAR(w.p_safe[k], 12.0 / 29.0, 1e-12);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(w.marginal(k, j), k == j ? 0.0 : 12.0 / 29.0, 1e-12);
  }
  // All tie: the ranking falls back on height, then id.
  const auto ranking = RankByWorlds(w, {0, 1, 2}, {0.5, 0.2, 0.5}, {"B", "C", "A"});
  ASSERT_EQ(ranking.size(), 3u);
  EXPECT_EQ(ranking[0].object, 2);  // "A": as high as "B", smaller id
  EXPECT_EQ(ranking[1].object, 0);
  EXPECT_EQ(ranking[2].object, 1);
}

// One likely relation, A supports B: A ranks last and would move B.
TEST(PossibleWorldsTest, LikelySupportRanksTheSupporterLast) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Constant(3, 3, 0.1);
  p(0, 1) = 0.9;
  const WorldSummary w = EnumerateWorlds(p);
  const auto ranking = RankByWorlds(w, {0, 1, 2}, {0.1, 0.2, 0.3}, {"A", "B", "C"});
  EXPECT_EQ(ranking.back().object, 0);
  EXPECT_EQ(ranking.back().would_move, std::vector<int>{1});
  EXPECT_GT(w.expected_cost[0], 0.85);
  EXPECT_LT(w.p_safe[0], 0.15);
}

TEST(PossibleWorldsTest, IndifferentClassifierGivesEqualCosts) {
  for (int n = 2; n <= 6; ++n) {
    const WorldSummary w = EnumerateWorlds(Eigen::MatrixXd::Constant(n, n, 0.5));
    for (int k = 1; k < n; ++k) {
      EXPECT_NEAR(w.expected_cost[k], w.expected_cost[0], 1e-9) << "N = " << n;
      EXPECT_NEAR(w.p_safe[k], w.p_safe[0], 1e-9) << "N = " << n;
    }
  }
}

// A certain classifier that says A supports B and B supports C (so A supports C, as the
// cascade does) reproduces the CSO answer: costs 2, 1, 0 and p_safe 0, 0, 1.
TEST(PossibleWorldsTest, CertainClassifierReproducesCso) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Constant(3, 3, 0.0);
  p(0, 1) = p(1, 2) = p(0, 2) = 1.0;  // exactly 0 and 1: clamped, costs stay finite
  const WorldSummary w = EnumerateWorlds(p);
  EXPECT_NEAR(w.expected_cost[0], 2.0, 1e-5);
  EXPECT_NEAR(w.expected_cost[1], 1.0, 1e-5);
  EXPECT_NEAR(w.expected_cost[2], 0.0, 1e-5);
  EXPECT_NEAR(w.p_safe[2], 1.0, 1e-5);
  EXPECT_NEAR(w.p_safe[0], 0.0, 1e-5);
  const auto ranking = RankByWorlds(w, {0, 1, 2}, {0.1, 0.2, 0.3}, {"A", "B", "C"});
  EXPECT_EQ(ranking.front().object, 2);
}

// 0 and 1 that contradict transitivity (A→B, B→C certain, A→C impossible): without clamping
// every consistent world would weigh 0. With it the costs are finite and the worlds decide.
TEST(PossibleWorldsTest, ContradictoryCertaintiesStayFinite) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Constant(3, 3, 0.0);
  p(0, 1) = p(1, 2) = 1.0;
  p(0, 2) = 0.0;
  const WorldSummary w = EnumerateWorlds(p);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(std::isfinite(w.expected_cost[k]));
    EXPECT_TRUE(std::isfinite(w.p_safe[k]));
  }
  EXPECT_NEAR(w.p_safe[2], 1.0, 1e-3);
}

TEST(PossibleWorldsTest, RejectsBadInput) {
  EXPECT_THROW(EnumerateWorlds(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  EXPECT_THROW(EnumerateWorlds(Eigen::MatrixXd::Zero(8, 8)), std::invalid_argument);
  Eigen::MatrixXd p = Eigen::MatrixXd::Constant(3, 3, 0.5);
  p(1, 2) = std::nan("");
  EXPECT_THROW(EnumerateWorlds(p), std::invalid_argument);
  EXPECT_THROW(EstimateWorlds(Eigen::MatrixXd::Constant(3, 3, 0.5), 0, 1), std::invalid_argument);
}

// The estimate converges to the exact answer: on random classifiers (uniform p, the hard case:
// many near-certain, contradicting outputs) for N = 4 and 5 the largest error of any expected
// cost or p_safe with 200,000 samples stays within what was measured (docs/algorithms/icso.md: about 0.05 in
// cost and 0.02 in p_safe at N = 6 with 100,000 samples; 0.1 and 0.03 at N = 7 with a
// million).
TEST(PossibleWorldsTest, EstimateIsCloseToExact) {
  for (int n = 4; n <= 5; ++n) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const Eigen::MatrixXd p = RandomProbabilities(n, 100 + seed);
      const WorldSummary exact = EnumerateWorlds(p);
      const WorldSummary estimate = EstimateWorlds(p, 200000, seed);
      EXPECT_FALSE(estimate.exact);
      for (int k = 0; k < n; ++k) {
        EXPECT_NEAR(estimate.expected_cost[k], exact.expected_cost[k], 0.1) << "N = " << n << " k = " << k;
        EXPECT_NEAR(estimate.p_safe[k], exact.p_safe[k], 0.05) << "N = " << n << " k = " << k;
      }
    }
  }
}

// The thesis' heuristic: exact over the k highest objects, the others not candidates.
TEST(PossibleWorldsTest, HighestObjectsHeuristicIsExactOverItsSubset) {
  const Eigen::MatrixXd p = RandomProbabilities(5, 9);
  const std::vector<double> heights = {0.3, 0.9, 0.1, 0.5, 0.7};  // object 2 is the lowest
  const WorldSummary top = SummariseHighestWorlds(p, heights, 4);
  const std::vector<int> kept = {1, 4, 3, 0};  // highest first
  Eigen::MatrixXd sub(4, 4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) sub(i, j) = p(kept[i], kept[j]);
  const WorldSummary exact = EnumerateWorlds(sub);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(top.expected_cost[kept[i]], exact.expected_cost[i], 1e-12);
    EXPECT_NEAR(top.p_safe[kept[i]], exact.p_safe[i], 1e-12);
  }
  EXPECT_TRUE(std::isinf(top.expected_cost[2]));
  EXPECT_EQ(top.p_safe[2], 0.0);
  EXPECT_EQ(top.worlds, 355);
  EXPECT_THROW(SummariseHighestWorlds(p, {0.1, 0.2}, 4), std::invalid_argument);
}

TEST(PossibleWorldsTest, SummariseIsExactUpToSixObjects) {
  EXPECT_TRUE(SummariseWorlds(Eigen::MatrixXd::Constant(6, 6, 0.3)).exact);
  const WorldSummary big = SummariseWorlds(Eigen::MatrixXd::Constant(10, 10, 0.3), 2000);
  EXPECT_FALSE(big.exact);
  EXPECT_EQ(big.expected_cost.size(), 10u);
}

}  // namespace
TEST(PossibleWorldsTest, APassedDeadlineStopsTheEstimateAtItsMinimumOfSamples) {
  const Eigen::MatrixXd p = Eigen::MatrixXd::Constant(12, 12, 0.5);
  const auto passed = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  const WorldSummary early = EstimateWorlds(p, 100000, 3, passed);
  EXPECT_EQ(early.worlds, kMinSamplesBeforeDeadline);
  EXPECT_FALSE(early.exact);
  const WorldSummary unbounded = EstimateWorlds(p, 1000, 3);
  EXPECT_EQ(unbounded.worlds, 1000);
  EXPECT_EQ(EstimateWorlds(p, 100, 3, passed).worlds, 100) << "never more samples than asked for";
}

}  // namespace pilesafe
