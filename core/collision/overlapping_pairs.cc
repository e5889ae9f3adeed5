#include "core/collision/overlapping_pairs.h"

#include "core/collision/broad_phase.h"
#include "core/common/demand.h"

namespace pilesafe {

std::vector<OverlappingPair> FindOverlappingPairs(const std::vector<ConvexPolyhedron>& polyhedra,
                                                  const std::vector<bool>& is_static, double tolerance) {
  PILESAFE_DEMAND(is_static.size() == polyhedra.size(), "one is_static flag per polyhedron");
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
