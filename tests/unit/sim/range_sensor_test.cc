#include "core/sim/range_sensor.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/common/input_error.h"

namespace pilesafe {
namespace {

SceneObject BoxAt(const std::string& id, const Eigen::Vector3d& p, const Eigen::Vector3d& size) {
  SceneObject o;
  o.id = id;
  o.shape = Box{size};
  o.pose.p_WB = p;
  return o;
}

RangeSensor Exact(std::string name) {
  RangeSensor s = SensorByName(name);
  s.sigma_a = s.sigma_b = 0.0;
  return s;
}

// The sensor at the origin looking along +x (identity pose).
TEST(RangeSensorTest, TheCentralRayMeetsTheNearFaceOfABoxAhead) {
  Scene scene;
  scene.objects = {BoxAt("A", {2.0, 0, 0}, {0.4, 1.0, 1.0})};
  const RangeSensor kinect = Exact("kinect");
  const RangeScan scan = SimulateScan(scene, kinect, Pose{}, 1);
  ASSERT_EQ(scan.width, 640);
  ASSERT_EQ(scan.height, 480);
  // The four rays around the image centre hit the face x = 1.8 near the axis.
  const size_t centre = 240 * 640 + 320;
  EXPECT_NEAR(scan.points_S[centre].x(), 1.8, 1e-6);
  EXPECT_EQ(scan.object[centre], 0);
  // The box spans ±0.5 m at 1.8 m: atan(0.5/1.8) = 15.5° of the 28.5° half-width.
  int hit_columns = 0;
  for (int c = 0; c < 640; ++c) hit_columns += scan.object[240 * 640 + c] == 0 ? 1 : 0;
  const double expected = 640 * (0.5 / 1.8) / std::tan(28.5 * std::numbers::pi / 180);
  EXPECT_NEAR(hit_columns, expected, 2.0);
  EXPECT_DOUBLE_EQ(scan.visible_fraction[0], 1.0);
  EXPECT_EQ(scan.returns(), std::count(scan.object.begin(), scan.object.end(), 0));
  // Every return lies on the box's near face.
  for (size_t k = 0; k < scan.points_S.size(); ++k) {
    if (scan.object[k] == 0) {
      ASSERT_NEAR(scan.points_S[k].x(), 1.8, 1e-5);
    }
  }
}

TEST(RangeSensorTest, AnObjectBehindAnotherIsPartlyOrWhollyHidden) {
  Scene scene;
  scene.objects = {BoxAt("front", {1.5, 0, 0}, {0.2, 0.4, 0.4}), BoxAt("behind", {3.0, 0, 0}, {0.2, 0.4, 0.4}),
                   BoxAt("half", {3.0, 0.6, 0}, {0.2, 0.8, 0.4})};
  const RangeScan scan = SimulateScan(scene, Exact("sr4000"), Pose{}, 1);
  EXPECT_DOUBLE_EQ(scan.visible_fraction[0], 1.0);
  EXPECT_DOUBLE_EQ(scan.visible_fraction[1], 0.0) << "wholly behind the front box";
  EXPECT_GT(scan.visible_fraction[2], 0.5);
  EXPECT_LT(scan.visible_fraction[2], 1.0);
}

TEST(RangeSensorTest, NoiseFollowsTheSensorsModelAndTheSeed) {
  Scene scene;
  scene.objects = {BoxAt("wall", {3.0, 0, 0}, {0.2, 20, 20})};
  const RangeSensor kinect = SensorByName("kinect");
  const RangeScan a = SimulateScan(scene, kinect, Pose{}, 7), b = SimulateScan(scene, kinect, Pose{}, 7);
  EXPECT_EQ(a.points_S, b.points_S);
  // Along the central row the wall is at x = 2.9: ranges scatter by σ(r) = 1.5 mm + 2.85e-3·r².
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int c = 300; c < 340; ++c) {
    const auto& p = a.points_S[240 * 640 + c];
    const double along = p.norm() - 2.9 / (p.x() / p.norm());
    sum += along;
    sum2 += along * along;
    ++n;
  }
  const double sigma = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sigma, 1.5e-3 + 2.85e-3 * 2.9 * 2.9, 0.01);
}

TEST(RangeSensorTest, TheFourSensorsAndTheirErrors) {
  EXPECT_EQ(SensorByName("kinect").width * SensorByName("kinect").height, 640 * 480);
  EXPECT_EQ(SensorByName("sr4000").width, 176);
  EXPECT_EQ(SensorByName("fotonic").height, 120);
  EXPECT_TRUE(SensorByName("sick_lms200").spherical);
  try {
    SensorByName("lidar");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"lidar\""), std::string::npos);
  }
  // The default mounting looks into the container: its forward axis points to −x and down.
  const Eigen::Vector3d forward = DefaultSensorPose().q_WB * Eigen::Vector3d::UnitX();
  EXPECT_LT(forward.x(), -0.9);
  EXPECT_LT(forward.z(), -0.3);
}

}  // namespace
}  // namespace pilesafe
