#include "core/sim/detection.h"

#include <gtest/gtest.h>

#include "core/common/input_error.h"

namespace pilesafe {
namespace {

// Seen from the origin looking along +x: "front" and "side" in full view, "hidden" behind
// "front", "far" beyond the Kinect's range; a floor under them.
Scene Row() {
  Scene scene;
  const auto box = [](std::string id, Eigen::Vector3d p, bool is_static = false) {
    SceneObject o;
    o.id = std::move(id);
    o.is_static = is_static;
    o.shape = Box{Eigen::Vector3d(0.3, 0.3, 0.3)};
    o.pose.p_WB = p;
    return o;
  };
  scene.objects = {box("front", {1.5, 0, 0}), box("hidden", {2.5, 0, 0}), box("side", {1.5, 0.5, 0}),
                   box("far", {5.0, -0.5, 0}), box("wall", {1.5, 0, -0.6}, true)};
  return scene;
}

TEST(DetectionTest, OnlyTheVisibleLayerIsDrawnAndTheTruthIsKept) {
  const SceneFile pile{.scene = Row()};
  const RangeScan scan = SimulateScan(pile.scene, SensorByName("kinect"), Pose{}, 1);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SceneFile d = SelectDetection(pile, scan, 1, seed);
    EXPECT_FALSE(d.scene.complete);
    EXPECT_EQ(d.truth, pile.scene.objects);
    ASSERT_EQ(d.scene.objects.size(), 2u);
    EXPECT_TRUE(d.scene.objects[0].id == "front" || d.scene.objects[0].id == "side") << d.scene.objects[0].id;
    EXPECT_EQ(d.scene.objects[1].id, "wall") << "static objects are kept";
  }
  const SceneFile both = SelectDetection(pile, scan, 2, 1);
  EXPECT_EQ(both.scene.objects[0].id, "front");
  EXPECT_EQ(both.scene.objects[1].id, "side");
  try {
    SelectDetection(pile, scan, 3, 1);
    FAIL() << "only two objects are visible";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("only 2 are in the visible layer"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SelectDetection(pile, scan, 0, 1), InputError);
}

}  // namespace
}  // namespace pilesafe
