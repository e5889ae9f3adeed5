#pragma once

#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/geometry/convex_polyhedron.h"

namespace pilesafe {

/// Pairs (i, j), i < j, of boxes that overlap once each is grown by `margin` metres on
/// every side (so touching boxes, and boxes closer than 2·margin, are reported).
/// Sweep and prune along x: O(n log n + pairs along x). Sorted by (i, j).
std::vector<std::pair<int, int>> FindOverlappingBoxes(const std::vector<Eigen::AlignedBox3d>& boxes,
                                                      double margin = 0.0);

/// FindOverlappingBoxes over the polyhedra's bounding boxes.
std::vector<std::pair<int, int>> FindNearbyPairs(const std::vector<ConvexPolyhedron>& polyhedra, double margin = 0.0);

}  // namespace pilesafe
