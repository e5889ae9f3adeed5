#include "core/collision/broad_phase.h"

#include <algorithm>
#include <numeric>

namespace pilesafe {

std::vector<std::pair<int, int>> FindOverlappingBoxes(const std::vector<Eigen::AlignedBox3d>& boxes, double margin) {
  const int n = static_cast<int>(boxes.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) { return boxes[i].min().x() < boxes[j].min().x(); });

  const auto overlaps = [&](int i, int j) {
    for (int k = 1; k < 3; ++k) {
      if (boxes[i].min()(k) - margin > boxes[j].max()(k) + margin ||
          boxes[j].min()(k) - margin > boxes[i].max()(k) + margin) {
        return false;
      }
    }
    return true;
  };

  std::vector<std::pair<int, int>> pairs;
  for (int s = 0; s < n; ++s) {
    const int i = order[s];
    for (int t = s + 1; t < n; ++t) {
      const int j = order[t];
      if (boxes[j].min().x() - margin > boxes[i].max().x() + margin) break;
      if (overlaps(i, j)) pairs.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::vector<std::pair<int, int>> FindNearbyPairs(const std::vector<ConvexPolyhedron>& polyhedra, double margin) {
  std::vector<Eigen::AlignedBox3d> boxes;
  boxes.reserve(polyhedra.size());
  for (const auto& p : polyhedra) boxes.push_back(p.bounding_box());
  return FindOverlappingBoxes(boxes, margin);
}

}  // namespace pilesafe
