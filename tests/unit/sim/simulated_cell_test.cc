#include "core/sim/simulated_cell.h"

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/io/scene_io.h"
#include "core/scene/container.h"
#include "core/sim/range_sensor.h"

namespace pilesafe {
namespace {

Scene Stack() { return ReadScene(std::string(PILESAFE_TEST_DATA_DIR) + "/stack_of_three.json"); }

TEST(SimulatedCellTest, RemovingTheBottomOfAStackMovesTheRest) {
  SimulatedCell cell(Stack(), {});
  EXPECT_EQ(cell.remaining(), 3);
  const CellRemoval removal = cell.Remove("bottom");
  EXPECT_EQ(removal.removed, "bottom");
  EXPECT_EQ(removal.moved, (std::vector<std::string>{"middle", "top"}));
  EXPECT_TRUE(removal.settled);
  EXPECT_EQ(cell.remaining(), 2);
  EXPECT_FALSE(cell.scene().FindObject("bottom"));
  // They fell on the floor: middle rests on it now, top on middle.
  EXPECT_NEAR(cell.scene().objects[*cell.scene().FindObject("middle")].pose.p_WB.z(), 0.15, 0.01);
}

// A box resting on a box at the ground's edge, its centre beyond that edge: once its support is
// taken it tips off the ground and falls out of the cell, and it is no longer in the pile.
TEST(SimulatedCellTest, AnObjectThatFallsOffTheGroundLeavesThePile) {
  Scene scene;
  scene.name = "edge";
  const auto box = [](const std::string& id, double x, double z) {
    SceneObject o;
    o.id = id;
    o.shape = Box{{0.3, 0.3, 0.3}};
    o.pose.p_WB = {x, 0, z};
    return o;
  };
  SceneObject ground = box("ground", 0, -0.05);
  ground.shape = Box{{2.0, 2.0, 0.1}};
  ground.is_static = true;
  scene.objects = {ground, box("support", 0.9, 0.15), box("over", 1.05, 0.45)};
  SimulatedCell cell(scene, {});
  const CellRemoval removal = cell.Remove("support");
  EXPECT_EQ(removal.moved, std::vector<std::string>{"over"});
  EXPECT_EQ(removal.fell_out, std::vector<std::string>{"over"});
  EXPECT_EQ(cell.remaining(), 0);
  EXPECT_FALSE(cell.scene().FindObject("over"));
}

TEST(SimulatedCellTest, RemovingTheTopMovesNothingAndLeavesThePoses) {
  SimulatedCell cell(Stack(), {});
  const Scene before = cell.scene();
  const CellRemoval removal = cell.Remove("top");
  EXPECT_TRUE(removal.moved.empty());
  for (const char* id : {"bottom", "middle"}) {
    const auto& a = before.objects[*before.FindObject(id)].pose.p_WB;
    const auto& b = cell.scene().objects[*cell.scene().FindObject(id)].pose.p_WB;
    EXPECT_LT((a - b).norm(), 2e-3) << id;
  }
}

TEST(SimulatedCellTest, TheSecondJudgeGivesMujocosVerdictOnTheSameRemoval) {
  EXPECT_FALSE(SimulatedCell(Stack(), {}).Remove("middle").mujoco_moved) << "off by default";
  SimulatedCell cell(Stack(), {.second_judge = true});
  const CellRemoval middle = cell.Remove("middle");
  EXPECT_EQ(middle.moved, std::vector<std::string>{"top"});
  ASSERT_TRUE(middle.mujoco_moved);
  EXPECT_EQ(*middle.mujoco_moved, std::vector<std::string>{"top"});
  // From the state Bullet left: top has fallen onto bottom.
  const CellRemoval bottom = cell.Remove("bottom");
  ASSERT_TRUE(bottom.mujoco_moved);
  EXPECT_EQ(*bottom.mujoco_moved, bottom.moved);
  EXPECT_EQ(bottom.moved, std::vector<std::string>{"top"});
}

TEST(SimulatedCellTest, DetectionsCarryNoiseAndMissesWithTheTruthKept) {
  CellOptions options;
  const SceneFile exact = SimulatedCell(Stack(), options).Detect();
  EXPECT_TRUE(exact.scene.complete);
  EXPECT_EQ(exact.scene.objects, Stack().objects);
  EXPECT_EQ(exact.truth, Stack().objects);

  options.noise_t = 0.05;
  options.miss_rate = 0.5;
  SimulatedCell cell(Stack(), options);
  int missed = 0, complete = 0;
  for (int scan = 0; scan < 200; ++scan) {
    const SceneFile d = cell.Detect();
    missed += 4 - static_cast<int>(d.scene.objects.size());
    complete += d.scene.complete ? 1 : 0;
    EXPECT_TRUE(d.scene.FindObject("floor")) << "static objects are never missed";
    EXPECT_EQ(d.scene.complete, d.scene.objects.size() == 4);
    EXPECT_EQ(d.truth.size(), 4u);
  }
  EXPECT_NEAR(missed / 600.0, 0.5, 0.08);      // 3 movable objects per scan
  EXPECT_NEAR(complete / 200.0, 0.125, 0.06);  // all three kept: 0.5³
}

// From clouds, the arm takes the object under the chosen detection: a second detection of
// an object takes that object; one on no object is a miss.
TEST(SimulatedCellTest, ASecondDetectionOfAnObjectTakesThatObject) {
  CellOptions options;
  const Scene pile = Stack();
  const auto top = *pile.FindObject("top");
  options.detector = [&](const RangeScan& scan, const Pose&) {
    std::vector<int> on_top;
    for (size_t ray = 0; ray < scan.object.size(); ++ray) {
      if (scan.object[ray] == static_cast<int>(top)) on_top.push_back(static_cast<int>(ray));
    }
    const auto split = on_top.begin() + static_cast<std::ptrdiff_t>(on_top.size() * 3 / 5);
    std::vector<CloudDetection> detections(3);
    for (size_t k = 0; k < detections.size(); ++k) {
      detections[k].object = pile.objects[top];
      detections[k].object.id = "D" + std::to_string(k);
    }
    detections[0].rays.assign(on_top.begin(), split);  // the larger share: named "top"
    detections[1].rays.assign(split, on_top.end());    // also on top
    detections[2].rays = {-1, -1};                     // on nothing
    return detections;
  };
  SimulatedCell cell(pile, options);
  const SceneFile detection = cell.Detect();
  EXPECT_TRUE(detection.scene.FindObject("top"));
  EXPECT_TRUE(cell.Has("D1"));
  EXPECT_FALSE(cell.Has("D2"));
  EXPECT_EQ(cell.Remove("D1").removed, "top");
  EXPECT_FALSE(cell.Has("top"));
}

// The last objects of an unloading often lie on the floor, some beside a side wall. The sensor
// that follows the pile must still see them: 1.5 m in front of an object on the floor, a Kinect
// 1.6 m high and 20° down sees it below its view, and one 0.86 m beside the middle outside it.
TEST(SimulatedCellTest, TheFollowingSensorSeesALyingObjectAnywhereOnTheFloor) {
  const RangeSensor kinect = SensorByName("kinect");
  for (const double x : {-0.4, -0.74, -1.7, -3.0, -4.4}) {
    for (const double y : {0.0, -0.47, 0.86}) {
      Scene pile;
      pile.objects = Container::Walls();
      SceneObject cylinder;
      cylinder.id = "C";
      cylinder.shape = Cylinder{0.107, 0.6};
      cylinder.pose.p_WB = {x, y, 0.107};
      cylinder.pose.q_WB = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());  // lying along y
      pile.objects.push_back(cylinder);
      const Pose X_WS = FollowingSensorPose(pile, kinect);
      EXPECT_LE(X_WS.p_WB.x(), DefaultSensorPose().p_WB.x());
      EXPECT_GE(X_WS.p_WB.x() - x, 1.5 - 1e-9) << "at least 1.5 m in front of it";
      const RangeScan scan = SimulateScan(pile, kinect, X_WS, 1);
      const auto on = std::count(scan.object.begin(), scan.object.end(), static_cast<int>(pile.objects.size()) - 1);
      EXPECT_GE(on, 1000) << "x " << x << " y " << y << ", sensor at x " << X_WS.p_WB.x();
    }
  }
}

// A detector that cannot make out the nearest object finds nothing in front of it. The
// following sensor then advances past it to the next object, whose detection the cell hands on.
TEST(SimulatedCellTest, TheFollowingSensorAdvancesPastAnObjectItCannotDetect) {
  Scene pile;
  pile.objects = Container::Walls();
  const auto box = [](const std::string& id, double x) {
    SceneObject o;
    o.id = id;
    o.shape = Box{{0.4, 0.4, 0.4}};
    o.pose.p_WB = {x, 0.0, 0.2};
    return o;
  };
  pile.objects.push_back(box("near", -0.5));  // 1.5 m in front of it, the far box is out of range
  pile.objects.push_back(box("far", -4.0));
  const int far = static_cast<int>(pile.objects.size()) - 1;
  CellOptions options;
  int scans = 0;
  options.detector = [&](const RangeScan& scan, const Pose&) {
    ++scans;
    CloudDetection d{.object = pile.objects.back()};
    for (size_t ray = 0; ray < scan.object.size(); ++ray) {
      if (scan.object[ray] == far) d.rays.push_back(static_cast<int>(ray));
    }
    return d.rays.size() >= 100 ? std::vector<CloudDetection>{d} : std::vector<CloudDetection>{};
  };
  SimulatedCell cell(pile, options);
  const SceneFile detection = cell.Detect();
  EXPECT_EQ(scans, 2);
  EXPECT_TRUE(detection.scene.FindObject("far"));
  EXPECT_NEAR(cell.last_sensor_pose().p_WB.x(), FollowingSensorPose(pile, SensorByName("kinect"), 1).p_WB.x(), 1e-12);
  EXPECT_LT(cell.last_sensor_pose().p_WB.x(), -0.5) << "past the near box";

  options.sensor_follows_pile = false;
  scans = 0;
  SimulatedCell fixed(pile, options);
  EXPECT_FALSE(fixed.Detect().scene.FindObject("far")) << "from the default mounting it is out of range";
  EXPECT_EQ(scans, 1);
}

// A cylinder held on a ramp by a chock rolls out of the container's open end once the chock is
// taken, and a kerb stops it on the ground. It has left the pile: the loop does not wait for a
// sensor to find it there.
TEST(SimulatedCellTest, AnObjectThatRollsOutOfTheContainerLeavesThePile) {
  Scene pile;
  pile.objects = Container::Walls();
  SceneObject ramp;
  ramp.id = "ramp";
  ramp.is_static = true;
  ramp.shape = Box{{1.0, 1.0, 0.05}};
  ramp.pose.p_WB = {-0.8, 0.0, 0.15};
  ramp.pose.q_WB = Eigen::AngleAxisd(15 * M_PI / 180, Eigen::Vector3d::UnitY());  // down towards +x
  SceneObject cylinder;
  cylinder.id = "C";
  cylinder.shape = Cylinder{0.1, 0.5};
  cylinder.pose.q_WB = ramp.pose.q_WB * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());  // lying along y
  cylinder.pose.p_WB = ramp.pose.ToIsometry() * Eigen::Vector3d(0.1, 0.0, 0.025 + 0.1);
  SceneObject chock;
  chock.id = "chock";
  chock.shape = Box{{0.1, 0.6, 0.1}};
  chock.pose.q_WB = ramp.pose.q_WB;
  chock.pose.p_WB = ramp.pose.ToIsometry() * Eigen::Vector3d(0.25, 0.0, 0.025 + 0.05);
  SceneObject kerb;  // stops it on the ground, in front of the open end
  kerb.id = "kerb";
  kerb.is_static = true;
  kerb.shape = Box{{0.1, 2.5, 0.1}};
  kerb.pose.p_WB = {1.0, 0.0, 0.05};
  pile.objects.push_back(ramp);
  pile.objects.push_back(kerb);
  pile.objects.push_back(cylinder);
  pile.objects.push_back(chock);
  SimulatedCell cell(pile, {});
  const CellRemoval removal = cell.Remove("chock");
  EXPECT_EQ(removal.moved, std::vector<std::string>{"C"});
  EXPECT_EQ(removal.fell_out, std::vector<std::string>{"C"});
  EXPECT_EQ(cell.remaining(), 0);
}

TEST(SimulatedCellTest, OnlyMovableObjectsOfThePileCanBeRemoved) {
  SimulatedCell cell(Stack(), {});
  EXPECT_THROW(cell.Remove("floor"), InputError);
  EXPECT_THROW(cell.Remove("nope"), InputError);
  CellOptions always_missed;
  always_missed.miss_rate = 1.0;
  EXPECT_THROW(SimulatedCell(Stack(), always_missed), InputError);
  EXPECT_EQ(TopmostObject(cell.scene()), std::optional<std::string>("top"));
}

}  // namespace
}  // namespace pilesafe
