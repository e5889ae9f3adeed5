#pragma once

#include <vector>

#include "core/collision/sat.h"
#include "core/geometry/bodies.h"
#include "core/geometry/convex_polyhedron.h"

namespace pilesafe {

/// A pair of objects (indices a < b) penetrating each other; `penetration.mtv_W` moves a out of b.
struct OverlappingPair {
  int a = 0;
  int b = 0;
  Penetration penetration;
};

/// Every pair of `polyhedra` penetrating by more than `tolerance` metres (exact SAT after a
/// sweep-and-prune broad phase), sorted by (a, b). Pairs of two static objects are left out.
/// @pre tolerance ≥ 0.
std::vector<OverlappingPair> FindOverlappingPairs(const Bodies& bodies, double tolerance);

}  // namespace pilesafe
