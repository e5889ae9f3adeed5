#include "core/decide/cso_decision.h"

#include <algorithm>
#include <tuple>

namespace pilesafe {

Decision DecideCso(const SupportAnalyzer& analyzer, const std::vector<std::string>& ids) {
  Decision decision;
  const auto& polyhedra = analyzer.polyhedra();
  for (size_t x = 0; x < polyhedra.size(); ++x) {
    if (analyzer.is_static()[x]) continue;
    RankedObject ranked;
    ranked.object = static_cast<int>(x);
    ranked.would_move = analyzer.WouldMove(ranked.object);
    ranked.expected_cost = static_cast<double>(ranked.would_move.size());
    ranked.p_safe = ranked.would_move.empty() ? 1.0 : 0.0;
    decision.ranking.push_back(std::move(ranked));
  }
  std::sort(decision.ranking.begin(), decision.ranking.end(), [&](const RankedObject& l, const RankedObject& r) {
    const double zl = polyhedra[l.object].centroid().z(), zr = polyhedra[r.object].centroid().z();
    return std::tie(l.expected_cost, zr, ids[l.object]) < std::tie(r.expected_cost, zl, ids[r.object]);
  });
  decision.any_safe = !decision.ranking.empty() && decision.ranking.front().expected_cost == 0.0;
  if (decision.any_safe) return decision;
  for (const auto& ranked : decision.ranking) {
    for (int hold : ranked.would_move) {
      if (analyzer.WouldMove(ranked.object, {hold}).empty()) decision.two_arm.push_back({ranked.object, hold});
    }
  }
  return decision;
}

}  // namespace pilesafe
