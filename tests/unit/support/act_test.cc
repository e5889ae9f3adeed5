#include "core/support/act.h"

#include <numbers>

#include <gtest/gtest.h>

namespace pilesafe {
namespace {

constexpr double kEpsilon = 0.002;

ConvexPolyhedron Make(const Shape& shape, const Eigen::Vector3d& p,
                      const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return ConvexPolyhedron::FromShape(shape, Pose{p, q});
}

TEST(ActTest, UpperObjectActsOnLowerWhicheverWayThePairIsGiven) {
  const auto floor = Make(Box{{4, 4, 0.2}}, {0, 0, -0.1});
  const auto box = Make(Box{{0.4, 0.4, 0.2}}, {0, 0, 0.1});
  const std::vector<ConvexPolyhedron> forward = {floor, box}, backward = {box, floor};
  EXPECT_EQ(FindActRelations(FindContacts(Bodies(forward, {true, false}), kEpsilon)),
            (std::vector<std::pair<int, int>>{{1, 0}}));
  EXPECT_EQ(FindActRelations(FindContacts(Bodies(backward, {false, true}), kEpsilon)),
            (std::vector<std::pair<int, int>>{{0, 1}}));
}

TEST(ActTest, PlankLeaningOnAVerticalSideIsUnidentified) {
  // A tall box and a plank standing against its vertical side: the plane is vertical.
  const auto tall = Make(Box{{0.4, 0.4, 1.2}}, {0, 0, 0.6});
  const auto plank = Make(Box{{0.05, 0.4, 1.0}}, {0.225, 0, 0.5});
  const auto contact = FindContact(tall, plank, kEpsilon);
  ASSERT_TRUE(contact.has_value());
  EXPECT_FALSE(ActOf(*contact).has_value());
}

TEST(ActTest, SlopedContactActsDownTheSlope) {
  // A box resting on a 30° slope (a big box turned about y): the box acts on the slope.
  const double angle = std::numbers::pi / 6;
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()));
  const auto slope = Make(Box{{3, 3, 0.2}}, {0, 0, 0}, tilt);
  const Eigen::Vector3d up = tilt * Eigen::Vector3d::UnitZ();
  const auto box = Make(Box{{0.3, 0.3, 0.3}}, (0.1 + 0.15) * up, tilt);
  const auto contact = FindContact(slope, box, kEpsilon);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->type, ContactType::kPolygon);
  EXPECT_EQ(ActOf(*contact), std::make_optional(std::pair(1, 0)));
}

TEST(ActTest, ObjectsAboveWalksUpToMovableObjectsOnly) {
  // Floor, a stack of three boxes, a static ceiling on the top box, and a box beside the
  // stack on the floor.
  const std::vector<ConvexPolyhedron> scene = {
      Make(Box{{4, 4, 0.2}}, {0, 0, -0.1}),       // 0 floor
      Make(Box{{0.4, 0.4, 0.2}}, {0, 0, 0.1}),    // 1 bottom
      Make(Box{{0.4, 0.4, 0.2}}, {0, 0, 0.3}),    // 2 middle
      Make(Box{{0.4, 0.4, 0.2}}, {0, 0, 0.5}),    // 3 top
      Make(Box{{4, 4, 0.2}}, {0, 0, 0.7}),        // 4 ceiling
      Make(Box{{0.4, 0.4, 0.2}}, {1.5, 0, 0.1}),  // 5 beside
  };
  const std::vector<bool> is_static = {true, false, false, false, true, false};
  const auto act = FindActRelations(FindContacts(Bodies(scene, is_static), kEpsilon));
  EXPECT_EQ(ObjectsAbove(1, act, is_static), (std::vector<int>{2, 3}));
  EXPECT_EQ(ObjectsAbove(3, act, is_static), std::vector<int>{});
  EXPECT_EQ(ObjectsAbove(5, act, is_static), std::vector<int>{});
  // The floor carries the movable objects standing on it and those above them, but a
  // walk never passes through the ceiling.
  EXPECT_EQ(ObjectsAbove(0, act, is_static), (std::vector<int>{1, 2, 3, 5}));
}

}  // namespace
}  // namespace pilesafe
