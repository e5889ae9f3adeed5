#include "core/collision/overlapping_pairs.h"

#include <cassert>

#include "core/collision/broad_phase.h"

namespace pilesafe {

std::vector<OverlappingPair> FindOverlappingPairs(const std::vector<ConvexPolyhedron>& polyhedra,
                                                  const std::vector<bool>& is_static, double tolerance) {
  assert(is_static.size() == polyhedra.size());
  std::vector<OverlappingPair> out;
  for (const auto& [a, b] : FindNearbyPairs(polyhedra)) {
    if (is_static[a] && is_static[b]) continue;
    if (auto penetration = CalcPenetration(polyhedra[a], polyhedra[b], tolerance)) {
      out.push_back({a, b, *penetration});
    }
  }
  return out;
}

}  // namespace pilesafe
