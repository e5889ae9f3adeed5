#include "core/collision/broad_phase.h"

#include <random>

#include <gtest/gtest.h>

namespace pilesafe {
namespace {

TEST(BroadPhaseTest, MatchesAllPairsOnRandomBoxes) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> where(0.0, 3.0), size(0.05, 0.6);
    std::vector<Eigen::AlignedBox3d> boxes;
    for (int i = 0; i < 150; ++i) {
      const Eigen::Vector3d lo(where(rng), where(rng), where(rng));
      boxes.emplace_back(lo, lo + Eigen::Vector3d(size(rng), size(rng), size(rng)));
    }
    for (double margin : {0.0, 0.01}) {
      std::vector<std::pair<int, int>> expected;
      for (int i = 0; i < 150; ++i) {
        for (int j = i + 1; j < 150; ++j) {
          Eigen::AlignedBox3d a = boxes[i], b = boxes[j];
          a.min().array() -= margin;
          a.max().array() += margin;
          b.min().array() -= margin;
          b.max().array() += margin;
          if (a.intersects(b)) expected.emplace_back(i, j);
        }
      }
      EXPECT_EQ(FindOverlappingBoxes(boxes, margin), expected) << "seed " << seed << " margin " << margin;
      EXPECT_GT(expected.size(), 10u);
    }
  }
}

TEST(BroadPhaseTest, TouchingBoxesArePaired) {
  const std::vector<Eigen::AlignedBox3d> boxes = {{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)},
                                                  {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 1, 1)},
                                                  {Eigen::Vector3d(2.5, 0, 0), Eigen::Vector3d(3, 1, 1)}};
  EXPECT_EQ(FindOverlappingBoxes(boxes), (std::vector<std::pair<int, int>>{{0, 1}}));
  EXPECT_EQ(FindOverlappingBoxes(boxes, 0.25), (std::vector<std::pair<int, int>>{{0, 1}, {1, 2}}));
}

}  // namespace
}  // namespace pilesafe
