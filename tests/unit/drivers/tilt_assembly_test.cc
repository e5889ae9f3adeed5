#include "drivers/sick_lms200/tilt_assembly.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace pilesafe::drivers {
namespace {

// Ranges of a tilted scan plane onto the wall x = d (sensor frame), beams over 180° at 1°.
ScanLine WallLine(double tilt, double d, const Eigen::Vector3d& offset) {
  ScanLine line;
  line.tilt = tilt;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int i = 0; i < 181; ++i) {
    const double az = (-90.0 + i) * std::numbers::pi / 180;
    const Eigen::Vector3d o = R * offset, u = R * Eigen::Vector3d(std::cos(az), std::sin(az), 0);
    const double t = u.x() > 1e-6 ? (d - o.x()) / u.x() : -1;
    line.ranges_m.push_back(t > 0 && t < 8 ? static_cast<float>(t) : std::nanf(""));
  }
  return line;
}

TEST(TiltAssemblyTest, ASweepOfAWallLiesOnTheWall) {
  TiltGeometry geometry;
  geometry.offset_S = Eigen::Vector3d(0.05, 0.0, 0.1);  // scanner 10 cm above, 5 cm ahead of the axis
  std::vector<ScanLine> lines;
  for (int k = -20; k <= 20; k += 5) lines.push_back(WallLine(k * std::numbers::pi / 180, 2.0, geometry.offset_S));
  const auto points = AssembleSweep(lines, geometry);
  ASSERT_EQ(points.size(), lines.size() * 181);
  int finite = 0;
  for (const auto& p : points) {
    if (!std::isfinite(p.x())) continue;
    ASSERT_NEAR(p.x(), 2.0, 1e-5);
    ++finite;
  }
  EXPECT_GT(finite, 1000);
  // Tilting nose down (positive) lowers the straight-ahead beam's spot on the wall.
  const auto& ahead_down = points[(lines.size() - 1) * 181 + 90];
  const auto& ahead_up = points[0 * 181 + 90];
  EXPECT_LT(ahead_down.z(), ahead_up.z());
}

TEST(TiltAssemblyTest, ALineWithAnotherBeamCountBecomesARowOfNoReturns) {
  const TiltGeometry geometry;
  const std::vector<float> full(361, 2.0f);
  const std::vector<ScanLine> lines = {{0.0, full}, {0.01, std::vector<float>(5, 2.0f)}, {0.02, {}}, {0.03, full}};
  const auto points = AssembleSweep(lines, geometry);
  ASSERT_EQ(points.size(), 4u * 361u) << "every row is as wide as the first";
  for (size_t i = 361; i < 3 * 361; ++i) EXPECT_TRUE(points[i].array().isNaN().all()) << i;
  EXPECT_TRUE(points[3 * 361].allFinite());
  EXPECT_TRUE(AssembleSweep({}, geometry).empty());
}

TEST(TiltAssemblyTest, MixedMeasurementsBetweenTwoSurfacesAreRemoved) {
  // A box edge at 1 m in front of a wall at 3 m; one beam straddles the edge (2.1 m).
  std::vector<float> ranges = {1.0f, 1.0f, 1.0f, 2.1f, 3.0f, 3.0f, 3.0f, 3.02f, 3.04f};
  EXPECT_EQ(RemoveMixedMeasurements(&ranges), 1);
  EXPECT_TRUE(std::isnan(ranges[3]));
  for (size_t i = 0; i < ranges.size(); ++i) {
    if (i != 3) {
      EXPECT_TRUE(std::isfinite(ranges[i])) << i << ": real surfaces, and a slanted one, stay";
    }
  }
  // A lone spike towards the sensor is not between two surfaces: kept.
  std::vector<float> spike = {3.0f, 3.0f, 1.0f, 3.0f, 3.0f};
  EXPECT_EQ(RemoveMixedMeasurements(&spike), 0);
}

}  // namespace
}  // namespace pilesafe::drivers
