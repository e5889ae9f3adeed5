#include "core/geometry/convex_polyhedron.h"

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "tests/common/test_helpers.h"

namespace pilesafe {
namespace {

using test::ThrowsInputError;
using test::VectorsNear;

constexpr double kTol = 1e-12;  // a few ulps on sums of metre-scale products

Pose RandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Pose pose;
  pose.p_WB = Eigen::Vector3d(u(rng), u(rng), u(rng));
  pose.q_WB = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
  return pose;
}

// Faces are planar, outward and counter-clockwise seen from outside; edges border the
// two faces they name.
void ExpectWellFormed(const ConvexPolyhedron& p) {
  for (const auto& face : p.faces()) {
    EXPECT_NEAR(face.n_W.norm(), 1.0, kTol);
    EXPECT_LT(face.n_W.dot(p.centroid()), face.offset) << "normal points outwards";
    for (size_t i = 0; i < face.loop.size(); ++i) {
      const Eigen::Vector3d& a = p.vertices()[face.loop[i]];
      const Eigen::Vector3d& b = p.vertices()[face.loop[(i + 1) % face.loop.size()]];
      const Eigen::Vector3d& c = p.vertices()[face.loop[(i + 2) % face.loop.size()]];
      EXPECT_NEAR(face.n_W.dot(a), face.offset, 1e-9);
      EXPECT_GT((b - a).cross(c - b).dot(face.n_W), 0.0) << "counter-clockwise from outside";
    }
  }
  for (const auto& edge : p.edges()) {
    const auto& left = p.faces()[edge.left_face].loop;
    bool found = false;
    for (size_t i = 0; i < left.size(); ++i) {
      found |= left[i] == edge.tail && left[(i + 1) % left.size()] == edge.head;
    }
    EXPECT_TRUE(found) << "left face runs tail → head";
  }
}

TEST(ConvexPolyhedronTest, BoxFeatures) {
  const auto p = ConvexPolyhedron::FromShape(Box{{0.6, 0.4, 0.2}}, Pose{});
  EXPECT_EQ(p.vertices().size(), 8u);
  EXPECT_EQ(p.edges().size(), 12u);
  EXPECT_EQ(p.faces().size(), 6u);
  EXPECT_EQ(p.unique_face_normals().size(), 3u);
  EXPECT_EQ(p.edge_families().size(), 3u);
  for (const auto& family : p.edge_families()) {
    EXPECT_TRUE(family.full_circle) << "four parallel edges, four quarter arcs";
  }
  EXPECT_NEAR(p.volume(), 0.6 * 0.4 * 0.2, kTol);
  EXPECT_TRUE(VectorsNear(p.centroid(), Eigen::Vector3d::Zero(), kTol));
  ExpectWellFormed(p);
}

TEST(ConvexPolyhedronTest, CylinderFeaturesMatchTheRegularPrism) {
  const int n = 36;
  const double r = 0.3, h = 0.8;
  const Pose pose{{1.0, 2.0, 3.0}, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()))};
  const auto p = ConvexPolyhedron::FromShape(Cylinder{r, h, n}, pose);
  EXPECT_EQ(p.vertices().size(), 72u);
  EXPECT_EQ(p.faces().size(), 38u);
  EXPECT_EQ(p.edges().size(), 108u);
  // 18 pairs of opposite side faces and the two caps; one side direction and 18 cap ones.
  EXPECT_EQ(p.unique_face_normals().size(), 19u);
  EXPECT_EQ(p.edge_families().size(), 19u);
  EXPECT_NEAR(p.volume(), n / 2.0 * r * r * std::sin(2 * std::numbers::pi / n) * h, 1e-12);
  EXPECT_TRUE(VectorsNear(p.centroid(), pose.p_WB, 1e-12));
  ExpectWellFormed(p);
}

TEST(ConvexPolyhedronTest, BarrelFeatures) {
  const auto p = ConvexPolyhedron::FromShape(Barrel{0.25, 0.3, 1.0, 36}, Pose{});
  EXPECT_EQ(p.vertices().size(), 108u);
  EXPECT_EQ(p.faces().size(), 74u);
  ExpectWellFormed(p);
  // 18 ring-edge families (full circles) and 36 side-edge families of two short arcs each.
  EXPECT_EQ(p.edge_families().size(), 54u);
  int full = 0;
  for (const auto& family : p.edge_families()) {
    full += family.full_circle;
    if (!family.full_circle) {
      EXPECT_EQ(family.arcs.size(), 2u);
    }
  }
  EXPECT_EQ(full, 18);
  // Barrel with equal radii is the cylinder: coplanar facets are merged.
  const auto straight = ConvexPolyhedron::FromShape(Barrel{0.3, 0.3, 1.0, 36}, Pose{});
  EXPECT_EQ(straight.faces().size(), 38u);
  EXPECT_EQ(straight.vertices().size(), 72u);
}

TEST(ConvexPolyhedronTest, HullOfPointsDropsInteriorPoints) {
  std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 0.1, 0.1}};
  const auto p = ConvexPolyhedron::FromPoints(points);
  EXPECT_EQ(p.vertices().size(), 4u);
  EXPECT_EQ(p.faces().size(), 4u);
  EXPECT_NEAR(p.volume(), 1.0 / 6.0, kTol);
  EXPECT_TRUE(VectorsNear(p.centroid(), Eigen::Vector3d(0.25, 0.25, 0.25), kTol));
  ExpectWellFormed(p);
}

TEST(ConvexPolyhedronTest, DegeneratePointSetsAreRejected) {
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ConvexPolyhedron::FromPoints({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}});
      },
      {"no volume"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ConvexPolyhedron::FromPoints({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}});
      },
      {"no volume"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ConvexPolyhedron::FromShape(Barrel{0.3, 0.2, 1, 36}, Pose{});
      },
      {"not be convex"}));
}

// Calls check(shape, p, hull, axis, trial) 200 times per shape kind: p the shape at a random
// pose, hull the same vertices as a hull of points (no closed form), axis random or, every
// fourth trial, one of p's face normals (exact ties).
void ForShapesAndAxes(std::uint64_t seed,
                      const std::function<void(const Shape&, const ConvexPolyhedron&, const ConvexPolyhedron&,
                                               const Eigen::Vector3d&, int)>& check) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  const std::vector<Shape> shapes = {Box{{0.6, 0.4, 0.2}}, Cylinder{0.3, 0.7, 36}, Cylinder{0.2, 0.5, 7},
                                     Barrel{0.2, 0.3, 0.9, 36}, Barrel{0.2, 0.25, 0.4, 5}};
  for (const auto& shape : shapes) {
    for (int trial = 0; trial < 200; ++trial) {
      const auto p = ConvexPolyhedron::FromShape(shape, RandomPose(rng));
      const auto hull = ConvexPolyhedron::FromPoints(p.vertices());
      Eigen::Vector3d axis(g(rng), g(rng), g(rng));
      if (trial % 4 == 0) axis = p.faces()[trial % p.faces().size()].n_W;
      check(shape, p, hull, axis, trial);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

// The closed-form projections of boxes, cylinders and barrels agree with scanning vertices.
TEST(ConvexPolyhedronTest, ClosedFormProjectionMatchesVertexScan) {
  ForShapesAndAxes(42, [](const Shape& shape, const ConvexPolyhedron& p, const ConvexPolyhedron& hull,
                          const Eigen::Vector3d& axis, int trial) {
    const Interval a = p.Project(axis);
    const Interval b = hull.Project(axis);
    ASSERT_NEAR(a.min, b.min, 1e-12) << ShapeKindName(shape) << " trial " << trial;
    ASSERT_NEAR(a.max, b.max, 1e-12) << ShapeKindName(shape) << " trial " << trial;
  });
}

TEST(ConvexPolyhedronTest, ProjectionBoundsHoldTheExactProjection) {
  ForShapesAndAxes(43, [](const Shape& shape, const ConvexPolyhedron& p, const ConvexPolyhedron& hull,
                          const Eigen::Vector3d& axis, int trial) {
    // The hull has no closed form: the centroid and the bounding box bound it.
    for (const ConvexPolyhedron* body : {&p, &hull}) {
      const Interval exact = body->Project(axis);
      const auto bounds = body->BoundProjection(axis);
      const double rounding = 1e-12 * axis.norm();
      ASSERT_LE(bounds.outer.min, exact.min + rounding) << ShapeKindName(shape) << " trial " << trial;
      ASSERT_LE(exact.min, bounds.inner.min + rounding) << ShapeKindName(shape) << " trial " << trial;
      ASSERT_LE(bounds.inner.max, exact.max + rounding) << ShapeKindName(shape) << " trial " << trial;
      ASSERT_LE(exact.max, bounds.outer.max + rounding) << ShapeKindName(shape) << " trial " << trial;
    }
    // Close for round shapes: within the polygon's sagitta, (1 − cos(π/n)) times the radius.
    const auto bounds = p.BoundProjection(axis);
    const double radius = 0.3;  // the largest of the round shapes here
    EXPECT_LT(bounds.outer.max - bounds.inner.max,
              axis.norm() * radius * (1.0 - std::cos(std::numbers::pi / 5)) + 1e-12);
  });
}

TEST(ConvexPolyhedronTest, TranslateMovesEverything) {
  std::mt19937_64 rng(7);
  auto p = ConvexPolyhedron::FromShape(Cylinder{0.3, 0.7, 36}, RandomPose(rng));
  const Eigen::Vector3d t(0.1, -0.2, 0.3);
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
  const Interval before = p.Project(axis);
  const auto expected = ConvexPolyhedron::FromPoints([&] {
    auto v = p.vertices();
    for (auto& x : v) x += t;
    return v;
  }());
  p.Translate(t);
  EXPECT_NEAR(p.Project(axis).min, before.min + axis.dot(t), kTol);
  EXPECT_TRUE(VectorsNear(p.centroid(), expected.centroid(), kTol));
  EXPECT_TRUE(VectorsNear(p.bounding_box().min(), expected.bounding_box().min(), kTol));
  for (size_t f = 0; f < p.faces().size(); ++f) {
    EXPECT_NEAR(p.faces()[f].offset, p.faces()[f].n_W.dot(p.vertices()[p.faces()[f].loop[0]]), 1e-9);
  }
}

// FromShape builds each shape once at the origin and moves it: moving a placed polyhedron
// again is the shape placed at the composed pose, feature for feature.
TEST(ConvexPolyhedronTest, TransformedIsTheShapeBuiltAtTheComposedPose) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  for (const Shape& shape :
       std::vector<Shape>{Box{{0.6, 0.4, 0.2}}, Cylinder{0.3, 0.7, 36}, Barrel{0.2, 0.3, 0.9, 9}}) {
    SCOPED_TRACE(ShapeKindName(shape));
    const Pose A = RandomPose(rng), B = RandomPose(rng);
    const Eigen::Isometry3d X_B = B.ToIsometry();
    const auto moved = ConvexPolyhedron::FromShape(shape, A).Transformed(X_B);
    Pose BA;
    BA.q_WB = B.q_WB * A.q_WB;
    BA.p_WB = X_B * A.p_WB;
    const auto built = ConvexPolyhedron::FromShape(shape, BA);
    ExpectWellFormed(moved);
    ASSERT_EQ(moved.vertices().size(), built.vertices().size());
    ASSERT_EQ(moved.faces().size(), built.faces().size());
    ASSERT_EQ(moved.edge_families().size(), built.edge_families().size());
    for (size_t v = 0; v < moved.vertices().size(); ++v) {
      EXPECT_TRUE(VectorsNear(moved.vertices()[v], built.vertices()[v], 1e-12));
    }
    for (size_t f = 0; f < moved.faces().size(); ++f) {
      EXPECT_TRUE(VectorsNear(moved.faces()[f].n_W, built.faces()[f].n_W, 1e-12));
      EXPECT_NEAR(moved.faces()[f].offset, built.faces()[f].offset, 1e-12);
    }
    for (size_t e = 0; e < moved.edge_families().size(); ++e) {
      EXPECT_TRUE(VectorsNear(moved.edge_families()[e].u_W, built.edge_families()[e].u_W, 1e-12));
    }
    EXPECT_TRUE(VectorsNear(moved.centroid(), built.centroid(), 1e-12));
    EXPECT_NEAR(moved.volume(), built.volume(), 1e-12);
    EXPECT_TRUE(VectorsNear(moved.bounding_box().max(), built.bounding_box().max(), 1e-12));
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector3d axis(g(rng), g(rng), g(rng));
      EXPECT_NEAR(moved.Project(axis).max, built.Project(axis).max, 1e-12);
      EXPECT_NEAR(moved.Project(axis).min, built.Project(axis).min, 1e-12);
    }
  }
}

TEST(ConvexPolyhedronTest, ShapesThatDifferInOneDimensionAreNotConfused) {
  const double a = ConvexPolyhedron::FromShape(Box{{0.5, 0.4, 0.3}}, Pose{}).volume();
  const double b = ConvexPolyhedron::FromShape(Box{{0.5, 0.4, 0.3000001}}, Pose{}).volume();
  EXPECT_NEAR(a, 0.06, 1e-15);
  EXPECT_NEAR(b, 0.5 * 0.4 * 0.3000001, 1e-15);
  EXPECT_EQ(ConvexPolyhedron::FromShape(Cylinder{0.3, 0.7, 36}, Pose{}).vertices().size(), 72u);
  EXPECT_EQ(ConvexPolyhedron::FromShape(Cylinder{0.3, 0.7, 12}, Pose{}).vertices().size(), 24u);
}

}  // namespace
}  // namespace pilesafe
