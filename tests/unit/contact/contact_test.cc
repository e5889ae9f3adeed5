#include "core/contact/contact.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "tests/common/test_helpers.h"

namespace pilesafe {
namespace {

using test::VectorsNear;

constexpr double kEpsilon = 0.002;  // docs/design.md's default contact tolerance
constexpr double kTol = 1e-9;       // exact geometry, metre scale

ConvexPolyhedron Make(const Shape& shape, const Eigen::Vector3d& p,
                      const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return ConvexPolyhedron::FromShape(shape, Pose{p, q});
}

Eigen::Quaterniond Rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

double PolygonArea(const Contact& c) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < c.points_W.size(); ++i) {
    sum += c.points_W[i].cross(c.points_W[(i + 1) % c.points_W.size()]);
  }
  return sum.dot(c.n_W) / 2.0;  // positive when counter-clockwise about n
}

const ConvexPolyhedron kFloor = Make(Box{{4, 4, 0.2}}, {0, 0, -0.1});

TEST(ContactTest, BoxOnBoxIsTheOverlapRectangle) {
  // A 0.4 × 0.4 box on a 0.6 × 0.6 one, shifted by 0.2 along x: 0.3 × 0.4 of it rests on it.
  const auto top = Make(Box{{0.4, 0.4, 0.2}}, {0.2, 0, 0.5});
  const auto bottom = Make(Box{{0.6, 0.6, 0.4}}, {0, 0, 0.2});
  const auto c = FindContact(top, bottom, kEpsilon);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->type, ContactType::kPolygon);
  EXPECT_TRUE(VectorsNear(c->n_W, Eigen::Vector3d(0, 0, -1), kTol)) << "from the top box down";
  EXPECT_NEAR(c->signed_distance, 0.0, kTol);
  ASSERT_EQ(c->points_W.size(), 4u);
  EXPECT_NEAR(PolygonArea(*c), 0.3 * 0.4, kTol) << "x from 0 to 0.3, y from -0.2 to 0.2";
  for (const auto& p : c->points_W) {
    EXPECT_NEAR(p.z(), 0.4, kTol);
    EXPECT_GE(p.x(), -kTol);
    EXPECT_LE(p.x(), 0.3 + kTol);
  }
}

TEST(ContactTest, RotatedBoxOnBoxKeepsItsOwnFace) {
  const auto top = Make(Box{{0.4, 0.4, 0.2}}, {0, 0, 0.5}, Rotation(std::numbers::pi / 4, {0, 0, 1}));
  const auto bottom = Make(Box{{0.6, 0.6, 0.4}}, {0, 0, 0.2});
  const auto c = FindContact(bottom, top, kEpsilon);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->type, ContactType::kPolygon);
  EXPECT_EQ(c->points_W.size(), 4u) << "the turned square lies inside the bigger one";
  EXPECT_NEAR(PolygonArea(*c), 0.16, kTol);
  EXPECT_TRUE(VectorsNear(c->n_W, Eigen::Vector3d(0, 0, 1), kTol)) << "from the bottom box up";
}

TEST(ContactTest, GapsAndPenetrationsWithinTheTolerance) {
  for (double gap : {-0.0019, -0.001, 0.0, 0.001, 0.0019}) {
    const auto box = Make(Box{{0.4, 0.4, 0.2}}, {0, 0, 0.1 + gap});
    const auto c = FindContact(box, kFloor, kEpsilon);
    ASSERT_TRUE(c.has_value()) << "gap " << gap;
    EXPECT_NEAR(c->signed_distance, gap, kTol);
    EXPECT_NEAR(c->points_W[0].z(), gap / 2, kTol) << "the plane lies midway";
  }
  for (double gap : {-0.0021, 0.0021, 0.01}) {
    EXPECT_FALSE(FindContact(Make(Box{{0.4, 0.4, 0.2}}, {0, 0, 0.1 + gap}), kFloor, kEpsilon)) << "gap " << gap;
  }
}

TEST(ContactTest, BoxOnItsEdgeGivesASegment) {
  const double half_diagonal = std::sqrt(2.0) * 0.1;
  const auto box = Make(Box{{0.5, 0.2, 0.2}}, {0, 0, half_diagonal}, Rotation(std::numbers::pi / 4, {1, 0, 0}));
  const auto c = FindContact(box, kFloor, kEpsilon);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->type, ContactType::kSegment);
  ASSERT_EQ(c->points_W.size(), 2u);
  EXPECT_NEAR((c->points_W[0] - c->points_W[1]).norm(), 0.5, kTol);
}

TEST(ContactTest, BoxOnACornerGivesAPoint) {
  // Body diagonal (1, 1, 1) turned onto −z: one corner down.
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0, 0, 1));
  const auto probe = Make(Box{{0.3, 0.3, 0.3}}, {0, 0, 0}, q);
  const double reach = -probe.Project(Eigen::Vector3d::UnitZ()).min;
  const auto box = Make(Box{{0.3, 0.3, 0.3}}, {0.1, 0.2, reach}, q);
  const auto c = FindContact(box, kFloor, kEpsilon);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->type, ContactType::kPoint);
  EXPECT_TRUE(VectorsNear(c->points_W[0], Eigen::Vector3d(0.1, 0.2, 0.0), kTol));

  // The same corner on the corner of another such box, upside down: vertex on vertex, dropped.
  const Eigen::Quaterniond down =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0, 0, -1));
  const auto under = Make(Box{{0.3, 0.3, 0.3}}, {0.1, 0.2, -reach}, down);
  EXPECT_FALSE(FindContact(box, under, kEpsilon)) << "vertex on vertex is unstable";
}

TEST(ContactTest, EdgeAcrossEdgeGivesAPoint) {
  const double s = std::sqrt(0.5) * 0.2;  // half-diagonal of a 0.2 square
  const auto lower = Make(Box{{0.6, 0.2, 0.2}}, {0, 0, 0}, Rotation(std::numbers::pi / 4, {1, 0, 0}));
  const auto upper = Make(Box{{0.2, 0.6, 0.2}}, {0.05, 0.03, 2 * s}, Rotation(std::numbers::pi / 4, {0, 1, 0}));
  const auto c = FindContact(upper, lower, kEpsilon);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->type, ContactType::kPoint);
  EXPECT_TRUE(VectorsNear(c->points_W[0], Eigen::Vector3d(0.05, 0.0, s), kTol)) << "where the two ridges cross";
}

TEST(ContactTest, CylinderStandingGivesItsEndPolygonAndLyingSideBySideASegment) {
  const auto standing = Make(Cylinder{0.2, 0.5, 36}, {0, 0, 0.25});
  const auto c = FindContact(standing, kFloor, kEpsilon);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->type, ContactType::kPolygon);
  EXPECT_EQ(c->points_W.size(), 36u);
  EXPECT_NEAR(std::abs(PolygonArea(*c)), 18 * 0.04 * std::sin(2 * std::numbers::pi / 36), kTol);

  // Two prisms lying along x with their vertex k = 0 turned towards each other: side by
  // side they touch along a line (parallel edges).
  const Eigen::Quaterniond lying = Rotation(std::numbers::pi / 2, {0, 1, 0});  // axis along x
  const auto left = Make(Cylinder{0.2, 1.0, 36}, {0, -0.2, 0.5}, lying * Rotation(std::numbers::pi / 2, {0, 0, 1}));
  const auto right = Make(Cylinder{0.2, 1.0, 36}, {0.3, 0.2, 0.5}, lying * Rotation(-std::numbers::pi / 2, {0, 0, 1}));
  const auto side = FindContact(left, right, kEpsilon);
  ASSERT_TRUE(side.has_value());
  EXPECT_EQ(side->type, ContactType::kSegment);
  EXPECT_NEAR((side->points_W[0] - side->points_W[1]).norm(), 0.7, 1e-9) << "overlap of x in [-0.2, 0.5]";
  // Each edge's faces lie 5° either side of the line joining the axes: that line is the
  // normal, not one face's normal (which the SAT axis of least overlap is).
  EXPECT_TRUE(VectorsNear(side->n_W, Eigen::Vector3d::UnitY(), 1e-9)) << side->n_W.transpose();
}

TEST(ContactTest, SwappingThePairFlipsTheNormalOnly) {
  const auto top = Make(Box{{0.4, 0.3, 0.2}}, {0.15, 0.05, 0.5}, Rotation(0.3, {0, 0, 1}));
  const auto bottom = Make(Box{{0.6, 0.6, 0.4}}, {0, 0, 0.2});
  const auto ab = FindContact(top, bottom, kEpsilon);
  const auto ba = FindContact(bottom, top, kEpsilon);
  ASSERT_TRUE(ab && ba);
  EXPECT_EQ(ab->type, ba->type);
  EXPECT_TRUE(VectorsNear(ab->n_W, -ba->n_W, kTol));
  EXPECT_NEAR(std::abs(PolygonArea(*ab)), std::abs(PolygonArea(*ba)), kTol);
  EXPECT_GT(PolygonArea(*ab), 0.0) << "counter-clockwise about n";
  EXPECT_GT(PolygonArea(*ba), 0.0) << "counter-clockwise about n";
}

TEST(ContactTest, RandomRestingBoxesGiveTheirFootprintOrTheOverlap) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE(::testing::Message() << "trial " << trial << " (seed 20261213)");
    const Eigen::Vector3d size(0.1 + 0.7 * u(rng), 0.1 + 0.7 * u(rng), 0.1 + 0.7 * u(rng));
    const double gap = (2 * u(rng) - 1) * 0.95 * kEpsilon;
    const double yaw = 2 * std::numbers::pi * u(rng);
    // On the floor, any yaw: the whole bottom face.
    const auto box = Make(Box{size}, {u(rng), u(rng), size.z() / 2 + gap}, Rotation(yaw, {0, 0, 1}));
    const auto on_floor = FindContact(box, kFloor, kEpsilon);
    ASSERT_TRUE(on_floor.has_value());
    EXPECT_EQ(on_floor->type, ContactType::kPolygon);
    EXPECT_NEAR(PolygonArea(*on_floor), size.x() * size.y(), 1e-9);
    EXPECT_NEAR(on_floor->signed_distance, gap, 1e-12);
    // On another axis-aligned box, shifted, with a gap (a penetration could make a side
    // face the axis of least overlap when the boxes barely overlap): the overlap rectangle.
    const Eigen::Vector3d below_size(0.1 + 0.7 * u(rng), 0.1 + 0.7 * u(rng), 0.3);
    const Eigen::Vector2d shift(u(rng) - 0.5, u(rng) - 0.5);
    const auto below = Make(Box{below_size}, {0, 0, 0.15});
    const auto above = Make(Box{size}, {shift.x(), shift.y(), 0.3 + size.z() / 2 + std::abs(gap)});
    const double wx = std::min(shift.x() + size.x() / 2, below_size.x() / 2) -
                      std::max(shift.x() - size.x() / 2, -below_size.x() / 2);
    const double wy = std::min(shift.y() + size.y() / 2, below_size.y() / 2) -
                      std::max(shift.y() - size.y() / 2, -below_size.y() / 2);
    const auto stacked = FindContact(above, below, kEpsilon);
    if (wx > 1e-6 && wy > 1e-6) {
      ASSERT_TRUE(stacked.has_value());
      EXPECT_EQ(stacked->type, ContactType::kPolygon);
      EXPECT_NEAR(PolygonArea(*stacked), wx * wy, 1e-9);
    } else if (wx < -1e-6 || wy < -1e-6) {
      EXPECT_FALSE(stacked.has_value() && stacked->type == ContactType::kPolygon) << "side by side, not on top";
    }
  }
}

TEST(ContactTest, NetworkOfAStackOfThree) {
  std::vector<ConvexPolyhedron> scene = {
      kFloor, Make(Box{{0.6, 0.6, 0.4}}, {0, 0, 0.2}), Make(Box{{0.5, 0.5, 0.3}}, {0, 0, 0.55}),
      Make(Box{{0.4, 0.4, 0.2}}, {0, 0, 0.8}), Make(Box{{0.4, 0.4, 0.2}}, {1.5, 1.5, 0.5})};  // floating
  const auto contacts = FindContacts(Bodies(scene, {true, false, false, false, false}), kEpsilon);
  ASSERT_EQ(contacts.size(), 3u);
  EXPECT_EQ(std::make_pair(contacts[0].a, contacts[0].b), std::make_pair(0, 1));
  EXPECT_EQ(std::make_pair(contacts[1].a, contacts[1].b), std::make_pair(1, 2));
  EXPECT_EQ(std::make_pair(contacts[2].a, contacts[2].b), std::make_pair(2, 3));
  for (const auto& c : contacts) EXPECT_EQ(c.type, ContactType::kPolygon);
}

}  // namespace
}  // namespace pilesafe
