#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace pilesafe {

/// The support variables of N detected objects: s(i, j) = SUPP(X_i, X_j) for i ≠ j (thesis
/// §5.3.3). A world assigns each of the N(N−1) variables 0 or 1; it is consistent when it is
/// transitive over distinct triples: s(i, j) ∧ s(j, k) ⇒ s(i, k) for distinct i, j, k.
/// Mutual support (s(i, j) ∧ s(j, i)) is allowed, as in the thesis (Eq. 5.20), so the
/// consistent worlds are the preorders on N objects: 29, 355, 6942, 209527 for N = 3…6
/// (thesis Table 5.2).

/// What the decision needs of the distribution over consistent worlds (Eqs. 5.19–5.23).
struct WorldSummary {
  /// P(s(i, j) = 1) under the renormalised distribution; the diagonal is 0.
  Eigen::MatrixXd marginal;
  /// Expected cost of removing X_k (Eq. 5.23): Σ_j marginal(k, j), the expected number of
  /// detected objects X_k supports.
  std::vector<double> expected_cost;
  /// P(X_k supports nothing): the probability of the worlds whose row k is all 0.
  std::vector<double> p_safe;
  /// Consistent worlds enumerated (exact), or samples drawn (estimated).
  std::int64_t worlds = 0;
  bool exact = true;
};

/// Probabilities are clamped to [kMinProbability, 1 − kMinProbability] before use, so that
/// classifier outputs of exactly 0 or 1 still leave every consistent world a positive weight.
inline constexpr double kMinProbability = 1e-6;

/// Exact summary by enumerating the consistent worlds (backtracking that adds one object at
/// a time and checks each triple as soon as its three variables are set: no inconsistent
/// world is ever completed). `p(i, j)` is the classifier's independent probability of
/// SUPP(X_i, X_j); the diagonal is ignored. Each world's weight is Π p or (1 − p) over its
/// variables (Eq. 5.19), renormalised over the consistent worlds (Eq. 5.22).
/// 33 ms for N = 6 and 1.5 s for N = 7 on this project's machine (icso_bench); N ≤ 7 only.
/// @throws std::invalid_argument when p is not square, N > 7, or an entry is not finite.
WorldSummary EnumerateWorlds(const Eigen::MatrixXd& p);

/// The number of consistent worlds of N objects, counted by the same enumeration (N ≤ 7).
std::int64_t CountConsistentWorlds(int n);

/// An estimate for any N: `samples` worlds drawn by sequential importance sampling. Each
/// sample sets the variables in the enumeration's order; a variable some triple forces takes
/// the forced value and multiplies the sample's weight by its probability, a free one is drawn
/// from p. A sample that reaches a contradiction gets weight 0. The self-normalised weighted
/// averages estimate the marginals and p_safe (consistent as samples → ∞; the error against
/// EnumerateWorlds is measured in the tests and docs/algorithms/icso.md).
/// With a `deadline`, sampling stops early once it has passed and at least
/// kMinSamplesBeforeDeadline samples are drawn (`worlds` says how many were).
/// @throws std::invalid_argument when p is not square, samples < 1, or an entry is not finite.
using Deadline = std::optional<std::chrono::steady_clock::time_point>;
inline constexpr int kMinSamplesBeforeDeadline = 256;
WorldSummary EstimateWorlds(const Eigen::MatrixXd& p, int samples, std::uint64_t seed, const Deadline& deadline = {});

/// The thesis' heuristic for many objects: exact enumeration over the `k` objects with the
/// highest centroids (`heights`, metres) only. Their costs count only each other; the others
/// are not candidates (expected cost +∞, p_safe 0, marginals 0).
/// @throws std::invalid_argument as EnumerateWorlds, or when heights.size() != p.rows().
WorldSummary SummariseHighestWorlds(const Eigen::MatrixXd& p, const std::vector<double>& heights, int k = 6);

/// Exact up to kMaxExactObjects, estimated with `samples` beyond.
inline constexpr int kMaxExactObjects = 6;
WorldSummary SummariseWorlds(const Eigen::MatrixXd& p, int samples = 100000, std::uint64_t seed = 1,
                             const Deadline& deadline = {});

}  // namespace pilesafe
