#include "core/learn/support_dataset.h"
#include "core/scene/container.h"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/sim/pile_generator.h"
#include "core/sim/simulated_cell.h"
#include "core/support/support_analyzer.h"

namespace pilesafe {
namespace {

Scene Pile(std::uint64_t seed) {
  PileOptions options;
  options.kind = "box";
  options.objects = 10;
  options.seed = seed;
  return GeneratePile(options).scene;
}

// The labels are the cascade of the complete pile, both ordered pairs of each detection are
// there, and the features are those of the pair in its order.
TEST(SupportDatasetTest, PairsAreLabelledWithTheCascadeOfTheCompletePile) {
  const Scene pile = Pile(2);
  const Pose X_WS = DefaultSensorPose();
  const RangeScan scan = SimulateScan(pile, SensorByName("kinect"), X_WS, 2);
  PairDatasetOptions options;
  options.detected = 3;
  options.subsets = 4;
  const auto samples = LabelPile(pile, scan, X_WS, options, 2);
  ASSERT_EQ(samples.size(), 4u * 3 * 2);

  std::vector<bool> is_static;
  for (const auto& o : pile.objects) is_static.push_back(o.is_static);
  const SupportAnalyzer analyzer(BuildBodies(pile.objects, "pile"),
                                 {.contact_tolerance = pile.contact_tolerance, .friction_max = pile.friction_max});
  std::set<std::tuple<int, int, int>> seen;
  for (const auto& s : samples) {
    EXPECT_FALSE(is_static[s.x]);
    EXPECT_FALSE(is_static[s.y]);
    const auto moves = analyzer.WouldMove(s.x);
    EXPECT_EQ(s.pair.supports, std::binary_search(moves.begin(), moves.end(), s.y));
    seen.insert({s.subset, s.x, s.y});
  }
  for (const auto& s : samples) {
    EXPECT_TRUE(seen.contains({s.subset, s.y, s.x})) << "both orders of each pair";
    // Swapping the pair swaps the heights and negates the box differences.
    const auto reverse =
        std::find_if(samples.begin(), samples.end(), [&](const PileSample& r) { return r.x == s.y && r.y == s.x; });
    EXPECT_FLOAT_EQ(reverse->pair.features[0], s.pair.features[1]);
    EXPECT_FLOAT_EQ(reverse->pair.features[2], -s.pair.features[2]);
    EXPECT_FLOAT_EQ(reverse->pair.features[8], s.pair.features[14]);
  }
}

TEST(SupportDatasetTest, TooFewVisibleObjectsIsAClearError) {
  const Scene pile = Pile(3);
  const RangeScan scan = SimulateScan(pile, SensorByName("kinect"), DefaultSensorPose(), 3);
  PairDatasetOptions options;
  options.detected = 10;  // all ten cannot all be in the visible layer
  EXPECT_THROW(LabelPile(pile, scan, DefaultSensorPose(), options, 3), InputError);
}

TEST(SupportDatasetTest, TheCellDetectsFromTheVisibleLayerAndKeepsTheScan) {
  CellOptions options;
  options.detect_visible = 3;
  SimulatedCell cell(Pile(2), options);
  const Scene detection = cell.Detect().scene;
  EXPECT_FALSE(detection.complete);
  const auto movable = std::count_if(detection.objects.begin(), detection.objects.end(),
                                     [](const SceneObject& o) { return !o.is_static; });
  EXPECT_EQ(movable, 3);
  ASSERT_NE(cell.last_scan(), nullptr);
  EXPECT_GT(cell.last_scan()->returns(), 100000);
}

TEST(SupportDatasetTest, FloorHeightIsTheTopOfTheFloor) {
  EXPECT_NEAR(FloorHeight(Pile(2)), 0.0, 1e-9);
  EXPECT_EQ(FloorHeight(Scene{}), 0.0);
}

}  // namespace
}  // namespace pilesafe
