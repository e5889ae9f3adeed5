// The Bullet shape of cylinders and barrels: its vertices are the true hull shrunk by the
// margin, exactly; its support point is the farthest vertex; inertia from the solid.
#include "core/physics/ring_hull_shape.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "core/geometry/convex_polyhedron.h"
#include "core/physics/physics_world.h"

namespace pilesafe {
namespace {

constexpr double kMargin = 0.001;

std::vector<RingHullShape::Ring> RingsOf(const Shape& shape) {
  if (const auto* c = std::get_if<Cylinder>(&shape)) return {{c->radius, -c->height / 2}, {c->radius, c->height / 2}};
  const auto& b = std::get<Barrel>(shape);
  return {{b.end_radius, -b.height / 2}, {b.mid_radius, 0.0}, {b.end_radius, b.height / 2}};
}

int SegmentsOf(const Shape& shape) {
  if (const auto* c = std::get_if<Cylinder>(&shape)) return c->segments;
  return std::get<Barrel>(shape).segments;
}

// Cylinders and barrels over the generator's size ranges and a few odd segment counts.
std::vector<Shape> Shapes() {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Shape> shapes;
  for (int segments : {36, 36, 36, 7, 64}) {
    shapes.push_back(Cylinder{0.1 + 0.3 * u(rng), 0.2 + 0.8 * u(rng), segments});
    const double end = 0.1 + 0.25 * u(rng);
    shapes.push_back(Barrel{end, end * (1.05 + 0.2 * u(rng)), 0.3 + 0.7 * u(rng), segments});
  }
  return shapes;
}

TEST(RingHullShape, IsTheHullWithEveryFaceMovedInwardsByTheMargin) {
  for (const auto& shape : Shapes()) {
    const auto hull = ConvexPolyhedron::FromShape(shape, Pose{});
    const RingHullShape rings(RingsOf(shape), SegmentsOf(shape), kMargin, btVector3(1, 1, 1));
    ASSERT_EQ(rings.vertices().size(), hull.vertices().size());
    for (const auto& face : hull.faces()) {
      // Every vertex inside the moved plane, and the plane touched: no face lost or tilted.
      double farthest = -1.0;
      for (const auto& v : rings.vertices())
        farthest = std::max(farthest, face.n_W.dot(Eigen::Vector3d(v.x(), v.y(), v.z())));
      EXPECT_NEAR(farthest, face.offset - kMargin, 1e-12);
      int on_plane = 0;
      for (const auto& v : rings.vertices()) {
        on_plane += std::abs(face.n_W.dot(Eigen::Vector3d(v.x(), v.y(), v.z())) - (face.offset - kMargin)) < 1e-12;
      }
      EXPECT_EQ(on_plane, static_cast<int>(face.loop.size()));
    }
  }
}

TEST(RingHullShape, SupportIsTheFarthestVertexInEveryDirection) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  for (const auto& shape : Shapes()) {
    const RingHullShape rings(RingsOf(shape), SegmentsOf(shape), kMargin, btVector3(1, 1, 1));
    std::vector<btVector3> directions{{1, 0, 0}, {0, 0, 1}, {0, 0, -1}, {-1, 0, 0}, {0, 0, 0}};
    for (int i = 0; i < 2000; ++i) directions.emplace_back(g(rng), g(rng), i % 3 == 0 ? 0.0 : g(rng));
    for (const auto& d : directions) {
      double farthest = -std::numeric_limits<double>::infinity();
      for (const auto& v : rings.vertices()) farthest = std::max(farthest, v.dot(d));
      EXPECT_NEAR(rings.localGetSupportingVertexWithoutMargin(d).dot(d), farthest, 1e-15 * (1 + d.length()));
    }
  }
}

TEST(RingHullShape, InertiaOfTheSolidMatchesTheClosedForms) {
  // A prism of many sides is close to the cylinder: I_z = m r²/2, I_x = m (3r² + h²)/12.
  const double r = 0.3, h = 0.8;
  const auto prism = ConvexPolyhedron::FromShape(Cylinder{r, h, 256}, Pose{});
  const Eigen::Vector3d inertia = InertiaDiagonalPerKg(prism, Eigen::Vector3d::Zero());
  EXPECT_NEAR(inertia.z(), r * r / 2, 1e-3 * r * r);
  EXPECT_NEAR(inertia.x(), (3 * r * r + h * h) / 12, 1e-3 * r * r);
  EXPECT_NEAR(inertia.y(), inertia.x(), 1e-12);
  // A box exactly, and about an off-centre point by the parallel-axis theorem.
  const auto box = ConvexPolyhedron::FromShape(Box{{0.2, 0.4, 0.6}}, Pose{});
  const Eigen::Vector3d about_centre = InertiaDiagonalPerKg(box, Eigen::Vector3d::Zero());
  EXPECT_NEAR(about_centre.x(), (0.16 + 0.36) / 12, 1e-12);
  EXPECT_NEAR(about_centre.z(), (0.04 + 0.16) / 12, 1e-12);
  const Eigen::Vector3d off(0.1, 0.0, 0.0);
  EXPECT_NEAR(InertiaDiagonalPerKg(box, off).z(), about_centre.z() + 0.01, 1e-12);
  EXPECT_NEAR(InertiaDiagonalPerKg(box, off).x(), about_centre.x(), 1e-12);
}

TEST(RingHullShape, ThinShapesKeepACore) {
  // A disc thinner than four margins: capped at a quarter of its half height.
  const RingHullShape disc({{0.2, -0.001}, {0.2, 0.001}}, 36, kMargin, btVector3(1, 1, 1));
  EXPECT_NEAR(disc.vertices().back().z(), 0.001 * 0.75, 1e-15);
  EXPECT_NEAR(disc.vertices().front().z(), -0.001 * 0.75, 1e-15);
  EXPECT_EQ(disc.getMargin(), kMargin);
}

}  // namespace
}  // namespace pilesafe
