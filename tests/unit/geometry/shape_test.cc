#include "core/geometry/shape.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tests/common/test_helpers.h"

namespace pilesafe {
namespace {

using test::ThrowsInputError;
using test::VectorsNear;

constexpr double kExact = 1e-15;  // vertices are computed with one cos/sin each

TEST(ShapeTest, CylinderVerticesLieAtTheDesignAngles) {
  const Cylinder cylinder{0.3, 1.0, 36};
  const auto points = ShapePoints(cylinder);
  ASSERT_EQ(points.size(), 72u);
  for (int k = 0; k < 36; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / 36;
    EXPECT_TRUE(VectorsNear(points[k], Eigen::Vector3d(0.3 * std::cos(angle), 0.3 * std::sin(angle), 0.5), kExact));
    EXPECT_TRUE(
        VectorsNear(points[36 + k], Eigen::Vector3d(0.3 * std::cos(angle), 0.3 * std::sin(angle), -0.5), kExact));
  }
  EXPECT_TRUE(VectorsNear(points[0], Eigen::Vector3d(0.3, 0, 0.5), kExact)) << "vertex 0 on +x";
}

TEST(ShapeTest, BarrelHasEndAndMiddleRings) {
  const auto points = ShapePoints(Barrel{0.2, 0.3, 0.8, 12});
  ASSERT_EQ(points.size(), 36u);
  EXPECT_TRUE(VectorsNear(points[0], Eigen::Vector3d(0.2, 0, 0.4), kExact));
  EXPECT_TRUE(VectorsNear(points[12], Eigen::Vector3d(0.3, 0, 0.0), kExact));
  EXPECT_TRUE(VectorsNear(points[24], Eigen::Vector3d(0.2, 0, -0.4), kExact));
}

TEST(ShapeTest, BoxCornersAreHalfTheSize) {
  const auto points = ShapePoints(Box{{0.6, 0.4, 0.2}});
  ASSERT_EQ(points.size(), 8u);
  for (const auto& p : points) {
    EXPECT_TRUE(VectorsNear(p.cwiseAbs(), Eigen::Vector3d(0.3, 0.2, 0.1), kExact));
  }
}

TEST(ShapeTest, InvalidShapesAreRejectedWithTheValue) {
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ValidateShape(Box{{0.6, 0.0, 0.3}});
      },
      {"box size [0.6, 0, 0.3]", "non-positive"}));
  EXPECT_TRUE(ThrowsInputError([] { ValidateShape(Box{{0.6, NAN, 0.3}}); }, {"box size"}));
  EXPECT_TRUE(ThrowsInputError([] { ValidateShape(Box{{0.6, 1e300, 0.3}}); }, {"box size", "absurd"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ValidateShape(Convex{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1e300}}});
      },
      {"beyond 1000 m"}));
  EXPECT_TRUE(ThrowsInputError([] { ValidateShape(Cylinder{-0.1, 1.0, 36}); }, {"cylinder radius -0.1"}));
  EXPECT_TRUE(ThrowsInputError([] { ValidateShape(Cylinder{0.1, 1.0, 2}); }, {"2 segments"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ValidateShape(Barrel{0.1, 0.2, 1.0, 1000000000});
      },
      {"1000000000 segments", "3 to 1024"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ValidateShape(Barrel{0.3, 0.2, 1.0, 36});
      },
      {"mid_radius 0.2", "end_radius 0.3", "not be convex"}));
  EXPECT_TRUE(ThrowsInputError([] { ValidateShape(Convex{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}); }, {"3 vertices"}));
  EXPECT_NO_THROW(ValidateShape(Barrel{0.3, 0.3, 1.0, 36})) << "mid = end is a cylinder: convex";
}

}  // namespace
}  // namespace pilesafe
