#pragma once

#include <string>
#include <vector>

#include "core/support/support_analyzer.h"

namespace pilesafe {

/// One movable object of the ranking.
struct RankedObject {
  int object = 0;
  double expected_cost = 0.0;  ///< objects expected to move when it is removed
  double p_safe = 0.0;         ///< probability that removing it moves nothing
  std::vector<int> would_move;
  int samples = 1;  ///< pose samples behind p_safe (1: the detected poses alone)
};

/// Remove `remove` while a second arm holds `hold`: nothing else moves.
struct TwoArmPair {
  int remove = 0;
  int hold = 0;
};

struct Decision {
  std::vector<RankedObject> ranking;  ///< best first
  bool any_safe = false;              ///< the best has cost 0
  std::vector<TwoArmPair> two_arm;    ///< filled only when no object is safe
};

/// The ranking of the CSO decision from each movable object's would_move set (indices into
/// `ids`): cost |would_move|, p_safe 1 or 0; ties go to the higher centroid
/// (`centroid_heights`, metres), then to the smaller id. Static objects (`is_static`) are
/// not ranked.
/// @pre would_move, centroid_heights, is_static and ids have one entry per object (checked:
/// ContractViolation, core/common/demand.h).
std::vector<RankedObject> RankByWouldMove(const std::vector<std::vector<int>>& would_move,
                                          const std::vector<double>& centroid_heights,
                                          const std::vector<bool>& is_static, const std::vector<std::string>& ids);

/// Every pair (X, Y) with Y in would_move[X] such that removing the movable object X while Y
/// is held moves nothing else, when no movable object's would_move is empty; otherwise none.
/// `would_move` is analyzer.WouldMoveAll().
std::vector<TwoArmPair> FindTwoArmPairs(const SupportAnalyzer& analyzer,
                                        const std::vector<std::vector<int>>& would_move);

/// The decision with the complete set of objects (thesis §5.4, CSO): the cost of removing X
/// is |would_move(X)| (Eq. 5.23 in the one, transitively closed, world), p_safe is 1 or 0.
/// Ties go to the higher centroid, then to the smaller id (`ids` names the objects).
/// When nothing is safe, every pair (X, Y) with Y in would_move(X) whose removal of X with
/// Y held moves nothing else is listed.
/// @pre analyzer.FindInconsistency() is empty; ids.size() == number of objects.
Decision DecideCso(const SupportAnalyzer& analyzer, const std::vector<std::string>& ids);

}  // namespace pilesafe
