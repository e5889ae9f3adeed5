#include "core/decide/cso_decision.h"

#include <algorithm>
#include <tuple>

#include "core/common/demand.h"

namespace pilesafe {

std::vector<RankedObject> RankByWouldMove(const std::vector<std::vector<int>>& would_move,
                                          const std::vector<double>& centroid_heights,
                                          const std::vector<bool>& is_static, const std::vector<std::string>& ids) {
  PILESAFE_DEMAND(centroid_heights.size() == would_move.size() && is_static.size() == would_move.size() &&
                      ids.size() == would_move.size(),
                  "would_move, centroid_heights, is_static and ids have one entry per object");
  std::vector<RankedObject> ranking;
  for (size_t x = 0; x < would_move.size(); ++x) {
    if (is_static[x]) continue;
    RankedObject ranked;
    ranked.object = static_cast<int>(x);
    ranked.would_move = would_move[x];
    ranked.expected_cost = static_cast<double>(ranked.would_move.size());
    ranked.p_safe = ranked.would_move.empty() ? 1.0 : 0.0;
    ranking.push_back(std::move(ranked));
  }
  std::sort(ranking.begin(), ranking.end(), [&](const RankedObject& l, const RankedObject& r) {
    const double zl = centroid_heights[l.object], zr = centroid_heights[r.object];
    return std::tie(l.expected_cost, zr, ids[l.object]) < std::tie(r.expected_cost, zl, ids[r.object]);
  });
  return ranking;
}

Decision DecideCso(const SupportAnalyzer& analyzer, const std::vector<std::string>& ids) {
  const auto& polyhedra = analyzer.polyhedra();
  const std::vector<std::vector<int>> would_move = analyzer.WouldMoveAll();
  std::vector<double> heights;
  for (const auto& body : polyhedra) heights.push_back(body.centroid().z());
  Decision decision;
  decision.ranking = RankByWouldMove(would_move, heights, analyzer.is_static(), ids);
  decision.any_safe = !decision.ranking.empty() && decision.ranking.front().expected_cost == 0.0;
  decision.two_arm = FindTwoArmPairs(analyzer, would_move);
  return decision;
}

std::vector<TwoArmPair> FindTwoArmPairs(const SupportAnalyzer& analyzer,
                                        const std::vector<std::vector<int>>& would_move) {
  const auto& is_static = analyzer.is_static();
  for (size_t x = 0; x < would_move.size(); ++x) {
    if (!is_static[x] && would_move[x].empty()) return {};
  }
  std::vector<TwoArmPair> pairs;
  for (size_t x = 0; x < would_move.size(); ++x) {
    if (is_static[x]) continue;
    for (int hold : would_move[x]) {
      if (analyzer.WouldMove(static_cast<int>(x), {hold}).empty()) pairs.push_back({static_cast<int>(x), hold});
    }
  }
  return pairs;
}

}  // namespace pilesafe
