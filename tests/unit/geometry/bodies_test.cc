#include "core/geometry/bodies.h"

#include <gtest/gtest.h>

#include "core/common/demand.h"

namespace pilesafe {
namespace {

ConvexPolyhedron Cube(const Eigen::Vector3d& p) { return ConvexPolyhedron::FromShape(Box{{1, 1, 1}}, Pose{.p_WB = p}); }

TEST(BodiesTest, OneStaticFlagPerPolyhedronOrAContractViolation) {
  EXPECT_THROW(Bodies({Cube({0, 0, 0})}, {true, false}), ContractViolation);
  const Bodies bodies({Cube({0, 0, 0}), Cube({2, 0, 0})}, {true, false});
  EXPECT_EQ(bodies.size(), 2);
  EXPECT_TRUE(bodies.is_static()[0]);
  EXPECT_FALSE(bodies.is_static()[1]);
}

TEST(BodiesTest, AddAppendsAndTranslateMovesOneObject) {
  Bodies bodies;
  EXPECT_TRUE(bodies.empty());
  bodies.Add(Cube({0, 0, 0}), true);
  bodies.Add(Cube({2, 0, 0}), false);
  bodies.Translate(1, {0, 0, 0.5});
  EXPECT_TRUE(bodies.polyhedra()[1].centroid().isApprox(Eigen::Vector3d(2, 0, 0.5)));
  EXPECT_TRUE(bodies.polyhedra()[0].centroid().isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_THROW(bodies.Translate(2, {0, 0, 1}), ContractViolation);
}

}  // namespace
}  // namespace pilesafe
