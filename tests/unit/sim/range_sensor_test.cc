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

// The sensor's geometry without its range errors.
RangeSensor Exact(std::string name) {
  RangeSensor s = SensorByName(name);
  s.model = RangeSensor::Model::kTimeOfFlight;
  s.sigma = s.bias = 0.0;
  return s;
}

// A wall facing the sensor (at the origin, looking along +x) at distance x.
Scene Wall(double x, const std::string& surface = "") {
  Scene scene;
  scene.objects = {BoxAt("wall", {x + 0.1, 0, 0}, {0.2, 40, 40})};
  scene.objects[0].surface = surface;
  return scene;
}

// Range errors of the returns on a wall at distance x: measured range − true range.
std::vector<double> WallErrors(const RangeScan& scan, double x) {
  std::vector<double> errors;
  for (const auto& p : scan.points_S) {
    if (!std::isfinite(p.x())) continue;
    const Eigen::Vector3d d = p.cast<double>().normalized();
    errors.push_back(p.cast<double>().norm() - x / d.x());
  }
  return errors;
}

// Equal point for point, no return where the other has none.
bool SameCloud(const RangeScan& a, const RangeScan& b) {
  if (a.points_S.size() != b.points_S.size()) return false;
  for (size_t k = 0; k < a.points_S.size(); ++k) {
    const bool fa = std::isfinite(a.points_S[k].x()), fb = std::isfinite(b.points_S[k].x());
    if (fa != fb || (fa && a.points_S[k] != b.points_S[k])) return false;
  }
  return true;
}

std::pair<double, double> MeanStd(const std::vector<double>& v) {
  double sum = 0, sum2 = 0;
  for (double x : v) sum += x, sum2 += x * x;
  const double mean = sum / v.size();
  return {mean, std::sqrt(sum2 / v.size() - mean * mean)};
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

TEST(RangeSensorTest, KinectDepthIsNoisyAndQuantisedAsPublished) {
  const RangeScan a = SimulateScan(Wall(2.0), SensorByName("kinect"), Pose{}, 7);
  EXPECT_TRUE(SameCloud(a, SimulateScan(Wall(2.0), SensorByName("kinect"), Pose{}, 7))) << "same seed";
  EXPECT_FALSE(SameCloud(a, SimulateScan(Wall(2.0), SensorByName("kinect"), Pose{}, 8)));
  // Depth z (along the optical axis) comes in steps of 2.85e-3·z² = 11.4 mm at 2 m, around
  // 2 m with σ_z = 0.0012 + 0.0019·1.6² = 6.1 mm before quantisation.
  const double step = 2.85e-3 * 4.0;
  std::vector<double> z;
  for (const auto& p : a.points_S) {
    if (!std::isfinite(p.x())) continue;
    z.push_back(p.x());
    ASSERT_NEAR(std::remainder(p.x(), step), 0.0, 1e-4) << p.x();
  }
  ASSERT_GT(z.size(), 300000u * 9 / 10);
  const auto [mean, std] = MeanStd(z);
  EXPECT_NEAR(mean, 2.0, 1e-3);
  EXPECT_GT(std, 0.006);  // σ_z and the quantisation's own spread (step/√12 = 3.3 mm)
  EXPECT_LT(std, 0.008);
}

TEST(RangeSensorTest, TimeOfFlightAndLaserErrorsHaveTheirSigmaAndBias) {
  for (const char* name : {"sr4000", "fotonic"}) {
    SCOPED_TRACE(name);
    const auto [mean, std] = MeanStd(WallErrors(SimulateScan(Wall(3.0), SensorByName(name), Pose{}, 3), 3.0));
    EXPECT_NEAR(mean, 0.0, 1e-3);
    EXPECT_NEAR(std, 0.01, 5e-4);
  }
  std::vector<double> biases;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto [mean, std] =
        MeanStd(WallErrors(SimulateScan(Wall(3.0), SensorByName("sick_lms200"), Pose{}, seed), 3.0));
    EXPECT_NEAR(std, 0.005, 5e-4);
    EXPECT_LE(std::abs(mean), 0.015 + 1e-3) << "systematic error within ±15 mm";
    biases.push_back(mean);
  }
  const auto [bias_mean, bias_spread] = MeanStd(biases);
  EXPECT_GT(bias_spread, 0.004) << "the systematic error changes from scan to scan";
}

TEST(RangeSensorTest, DarkRubberLosesReturnsWhereCartonDoesNot) {
  const RangeSensor sensor = SensorByName("sr4000");
  const double rays = sensor.width * sensor.height;
  const double rubber = SimulateScan(Wall(3.0, "rubber"), sensor, Pose{}, 1).returns() / rays;
  const double carton = SimulateScan(Wall(3.0, "carton"), sensor, Pose{}, 1).returns() / rays;
  EXPECT_LT(rubber, 0.5);
  EXPECT_GT(rubber, 0.2);
  EXPECT_GT(carton, 0.99);
}

TEST(RangeSensorTest, TimeOfFlightMixesPixelsAtDepthEdgesAndKinectDoesNot) {
  Scene scene = Wall(3.0);
  scene.objects.push_back(BoxAt("box", {1.5, 0, 0}, {0.2, 0.5, 0.5}));
  const auto floating = [&](const RangeSensor& sensor) {
    int n = 0;
    for (const auto& p : SimulateScan(scene, sensor, Pose{}, 5).points_S) n += p.x() > 1.7 && p.x() < 2.8 ? 1 : 0;
    return n;
  };
  RangeSensor sr4000 = SensorByName("sr4000");
  sr4000.sigma = 0.0;
  EXPECT_GT(floating(sr4000), 20);  // along the box's outline, about half its edge pixels
  EXPECT_EQ(floating(SensorByName("kinect")), 0);
}

TEST(RangeSensorTest, TheFourSensorsMatchThesisTable31) {
  struct Row {
    const char* name;
    int width, height;
    double h_deg, v_deg, max_range;
  };
  for (const Row& row : {Row{"kinect", 640, 480, 57, 43, 3.5}, Row{"sr4000", 176, 144, 43, 34, 5},
                         Row{"fotonic", 160, 120, 70, 50, 7}, Row{"sick_lms200", 181, 850, 180, 45, 8}}) {
    SCOPED_TRACE(row.name);
    const RangeSensor s = SensorByName(row.name);
    EXPECT_EQ(s.width, row.width);
    EXPECT_EQ(s.height, row.height);
    EXPECT_NEAR(s.h_fov, row.h_deg * std::numbers::pi / 180, 1e-12);
    EXPECT_NEAR(s.v_fov, row.v_deg * std::numbers::pi / 180, 1e-12);
    EXPECT_EQ(s.max_range, row.max_range);
    // The field of view as the rays see it: a wall 1 m ahead, the outermost returns.
    const RangeScan scan = SimulateScan(Wall(1.0), Exact(row.name), Pose{}, 1);
    double widest = 0;
    for (const auto& p : scan.points_S) {
      if (std::isfinite(p.x())) widest = std::max(widest, std::atan2(std::abs(double(p.y())), double(p.x())));
    }
    // (The wall ends at ±20 m, and rays beyond the maximum range, 1 / cos θ > max_range, return nothing.)
    EXPECT_NEAR(widest, std::min({s.h_fov / 2, std::atan(20.0), std::acos(1.0 / s.max_range)}), s.h_fov / s.width)
        << "half-width of the view";
  }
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
