#include "drivers/kinect/depth_to_points.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace pilesafe::drivers {
namespace {

// A depth image of the plane n·p = d (sensor frame), rendered by intersecting each pixel's ray.
std::vector<std::uint16_t> PlaneImage(const Eigen::Vector3d& n, double d, const PinholeIntrinsics& k) {
  std::vector<std::uint16_t> image(static_cast<std::size_t>(k.width) * k.height, 0);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      // Ray through pixel (u, v) with optical depth 1: optical (x, y, 1) → sensor (1, −x, −y).
      const Eigen::Vector3d ray(1.0, -(u - k.cx) / k.fx, -(v - k.cy) / k.fy);
      const double t = d / n.dot(ray);  // optical depth of the hit
      if (t > 0.4 && t < 4.0)
        image[static_cast<std::size_t>(v) * k.width + u] = static_cast<std::uint16_t>(std::lround(t * 1e3));
    }
  }
  return image;
}

TEST(DepthToPointsTest, AWallFacingTheSensorComesBackAtItsDistance) {
  const PinholeIntrinsics k = KinectDepthIntrinsics();
  const auto points = DepthToPoints(PlaneImage(Eigen::Vector3d::UnitX(), 2.0, k), k);
  ASSERT_EQ(points.size(), 640u * 480u);
  for (const auto& p : points) ASSERT_FLOAT_EQ(p.x(), 2.0f);
  // Pixel (339, 242), next to the principal point (339.31, 242.74): just left of and above
  // the optical axis; the left edge of the image is to the left (+y).
  const auto& centre = points[242 * 640 + 339];
  EXPECT_NEAR(centre.y(), (339.31 - 339) / 594.21 * 2.0, 1e-6);
  EXPECT_NEAR(centre.z(), (242.74 - 242) / 591.04 * 2.0, 1e-6);
  EXPECT_GT(points[240 * 640 + 0].y(), 1.0f);
  EXPECT_GT(points[0].z(), 0.7f) << "row 0 is the top";
  // Half-width at 2 m: cx / fx · 2 = 1.142 m.
  EXPECT_NEAR(points[240 * 640 + 0].y(), 339.31 / 594.21 * 2.0, 1e-4);
}

TEST(DepthToPointsTest, ATiltedPlaneStaysPlanarWithItsNormal) {
  const PinholeIntrinsics k = KinectDepthIntrinsics();
  const Eigen::Vector3d n = Eigen::Vector3d(1.0, 0.3, -0.4).normalized();
  const double d = 1.5;
  const auto points = DepthToPoints(PlaneImage(n, d, k), k);
  int checked = 0;
  for (const auto& p : points) {
    if (!std::isfinite(p.x())) continue;
    // Millimetre depth rounding: within 0.5 mm along the ray, less along the normal.
    ASSERT_NEAR(n.dot(p.cast<double>()), d, 6e-4);
    ++checked;
  }
  EXPECT_GT(checked, 100000);
}

TEST(DepthToPointsTest, NoReadingIsNaNAndProjectionInvertsTheConversion) {
  PinholeIntrinsics k = KinectDepthIntrinsics();
  k.width = 4;
  k.height = 3;
  k.cx = 1.5;
  k.cy = 1.0;
  k.fx = k.fy = 2.0;
  const std::vector<std::uint16_t> image = {0, 1000, 1000, 1000, 1000, 2500, 1000, 1000, 1000, 1000, 1000, 0};
  const auto points = DepthToPoints(image, k);
  EXPECT_TRUE(std::isnan(points[0].x()));
  EXPECT_TRUE(std::isnan(points[11].x()));
  const Eigen::Vector3d pixel = ProjectToDepthPixel(points[5].cast<double>(), k);  // u = 1, v = 1
  EXPECT_NEAR(pixel.x(), 1.0, 1e-6);
  EXPECT_NEAR(pixel.y(), 1.0, 1e-6);
  EXPECT_NEAR(pixel.z(), 2500.0, 1e-3);
}

}  // namespace
}  // namespace pilesafe::drivers
