#include "core/collision/overlapping_pairs.h"

#include "core/collision/broad_phase.h"

namespace pilesafe {

std::vector<OverlappingPair> FindOverlappingPairs(const Bodies& bodies, double tolerance) {
  const std::vector<ConvexPolyhedron>& polyhedra = bodies.polyhedra();
  const std::vector<bool>& is_static = bodies.is_static();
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
