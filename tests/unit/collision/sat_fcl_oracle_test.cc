// SAT against an independent oracle: FCL's penetration depth (specialised box–box, libccd
// GJK/EPA for prisms), on seeded random overlapping pairs. Where the two disagree, SAT's
// answer is checked without SAT: translating A by the MTV (plus a hair) makes FCL's
// boolean GJK find them apart, by a hair less leaves them overlapping, and translating by
// the same length along many other directions leaves them overlapping too.
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <random>

#include <fcl/fcl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/collision/sat.h"
#include "tests/common/fcl_shapes.h"

namespace pilesafe {
namespace {

constexpr std::uint64_t kSeed = 20261213;
constexpr int kPairsPerCategory = 2000;
constexpr double kHair = 1e-5;       // metres: above FCL's GJK tolerance of 1e-6
constexpr double kAgreement = 1e-6;  // metres: |SAT − FCL| within this counts as agreement
constexpr int kDirectionsPerCheck = 64;

struct Body {
  Shape shape;
  Pose pose;
};

using test::ToFcl;

class FclPair {
 public:
  FclPair(const Body& a, const Body& b)
      : a_(ToFcl(a.shape), a.pose.ToIsometry()), b_(ToFcl(b.shape), b.pose.ToIsometry()), X_a_(a.pose.ToIsometry()) {}

  /// FCL's penetration depth, or nullopt when it finds no collision.
  std::optional<double> Depth() {
    fcl::CollisionRequestd request(1, true);
    fcl::CollisionResultd result;
    a_.setTransform(X_a_);
    fcl::collide(&a_, &b_, request, result);
    if (!result.isCollision()) return std::nullopt;
    return result.getContact(0).penetration_depth;
  }

  /// Whether FCL's boolean GJK finds A, translated by t_W, colliding with B.
  bool CollidesAfter(const Eigen::Vector3d& t_W) {
    Eigen::Isometry3d X = X_a_;
    X.translation() += t_W;
    a_.setTransform(X);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&a_, &b_, request, result);
    return result.isCollision();
  }

 private:
  fcl::CollisionObjectd a_;
  fcl::CollisionObjectd b_;
  Eigen::Isometry3d X_a_;
};

enum class Category { kRandom, kStackedAligned, kBoxInBox, kEdgeCrossing, kRandomPrisms };
const char* Name(Category c) {
  static constexpr const char* kNames[] = {"random boxes", "aligned stacked boxes", "box inside box",
                                           "edge-on-edge crossings", "random prisms and barrels"};
  return kNames[static_cast<int>(c)];
}

class PairGenerator {
 public:
  explicit PairGenerator(std::uint64_t seed) : rng_(seed) {}

  std::pair<Body, Body> Make(Category category) {
    switch (category) {
      case Category::kRandom: return Near(RandomBox(), RandomBox());
      case Category::kRandomPrisms: {
        const Shape shapes[] = {RandomBox(), RandomCylinder(), RandomBarrel()};
        return Near(shapes[Index(3)], shapes[1 + Index(2)]);
      }
      case Category::kStackedAligned: {
        // Face to face, exactly axis-aligned (sometimes turned by exact quarter turns).
        const Box a = RandomBox(), b = RandomBox();
        const double overlap = Uniform(1e-4, 0.05);
        const Eigen::Vector3d p_a(Uniform(-0.2, 0.2), Uniform(-0.2, 0.2), (a.size.z() + b.size.z()) / 2 - overlap);
        const Eigen::Quaterniond q =
            Index(2) ? Eigen::Quaterniond::Identity()
                     : Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
        return {{a, {p_a, q}}, {b, {}}};
      }
      case Category::kBoxInBox: {
        const Box outer{{Uniform(0.5, 1.0), Uniform(0.5, 1.0), Uniform(0.5, 1.0)}};
        const Box inner{{Uniform(0.05, 0.2), Uniform(0.05, 0.2), Uniform(0.05, 0.2)}};
        const Eigen::Vector3d p(Uniform(-0.1, 0.1), Uniform(-0.1, 0.1), Uniform(-0.1, 0.1));
        return {{inner, {p, RandomRotation()}}, {outer, {Eigen::Vector3d::Zero(), RandomRotation()}}};
      }
      case Category::kEdgeCrossing: {
        // Each box stands on an edge; the two edges cross (at a random angle), overlapping a little.
        const Box a = RandomBox(), b = RandomBox();
        const Eigen::Quaterniond q_a(Eigen::AngleAxisd(Uniform(0, std::numbers::pi), Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(std::numbers::pi / 4, Eigen::Vector3d::UnitX()));
        const Eigen::Quaterniond q_b(Eigen::AngleAxisd(std::numbers::pi / 4, Eigen::Vector3d::UnitX()));
        const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
        const auto reach = [&](const Box& box, const Eigen::Quaterniond& q) {
          return ConvexPolyhedron::FromShape(box, Pose{{0, 0, 0}, q}).Project(up).max;
        };
        const double z = reach(a, q_a) + reach(b, q_b) - Uniform(1e-4, 0.02);
        return {{a, {{Uniform(-0.05, 0.05), Uniform(-0.05, 0.05), z}, q_a}}, {b, {{0, 0, 0}, q_b}}};
      }
    }
    return {};
  }

 private:
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int Index(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  Box RandomBox() { return Box{{Uniform(0.1, 0.8), Uniform(0.1, 0.8), Uniform(0.1, 0.8)}}; }
  Cylinder RandomCylinder() { return Cylinder{Uniform(0.1, 0.4), Uniform(0.2, 1.0), 36}; }
  Barrel RandomBarrel() {
    const double end = Uniform(0.1, 0.35);
    return Barrel{end, end * Uniform(1.0, 1.25), Uniform(0.2, 1.0), 36};
  }
  Eigen::Quaterniond RandomRotation() {
    std::normal_distribution<double> g;
    return Eigen::Quaterniond(g(rng_), g(rng_), g(rng_), g(rng_)).normalized();
  }
  // B at the origin, A at a random offset short of the sum of their bounding radii.
  std::pair<Body, Body> Near(const Shape& a, const Shape& b) {
    const auto radius = [](const Shape& s) {
      double r = 0;
      for (const auto& p : ShapePoints(s)) r = std::max(r, p.norm());
      return r;
    };
    std::normal_distribution<double> g;
    const Eigen::Vector3d direction = Eigen::Vector3d(g(rng_), g(rng_), g(rng_)).normalized();
    const double distance = Uniform(0.0, 0.9) * (radius(a) + radius(b));
    return {{a, {distance * direction, RandomRotation()}}, {b, {Eigen::Vector3d::Zero(), RandomRotation()}}};
  }

  std::mt19937_64 rng_;
};

// Checks SAT's answer without SAT. Returns an empty string when it holds, else why not.
std::string CheckWithoutSat(FclPair& fcl, const Penetration& p, std::mt19937_64& rng, bool thorough) {
  const Eigen::Vector3d unit = p.mtv_W / p.depth;
  if (fcl.CollidesAfter(p.mtv_W + kHair * unit)) return "still colliding just past the MTV";
  if (p.depth > 2 * kHair && !fcl.CollidesAfter(p.mtv_W - kHair * unit)) {
    return "already apart just short of the MTV: it is not minimal";
  }
  if (!thorough || p.depth <= 2 * kHair) return "";
  std::normal_distribution<double> g;
  for (int i = 0; i < kDirectionsPerCheck; ++i) {
    const Eigen::Vector3d u = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    if (!fcl.CollidesAfter((p.depth - kHair) * u)) return "a shorter translation separates them";
  }
  return "";
}

TEST(SatFclOracleTest, AgreesWithFclOrIsProvenRight) {
  PairGenerator generator(kSeed);
  std::mt19937_64 check_rng(kSeed + 1);
  struct Tally {
    int compared = 0, agreed = 0, fcl_missed = 0, fcl_wrong_depth = 0, sat_checked = 0;
    double worst_agreed = 0.0;
    double fcl_deeper = 0.0, fcl_shallower = 0.0;  // largest FCL − SAT either way, metres
  };
  std::map<Category, Tally> tallies;
  int compared = 0;
  for (Category category : {Category::kRandom, Category::kRandomPrisms, Category::kStackedAligned, Category::kBoxInBox,
                            Category::kEdgeCrossing}) {
    Tally& tally = tallies[category];
    for (int attempt = 0; tally.compared < kPairsPerCategory; ++attempt) {
      ASSERT_LT(attempt, 50 * kPairsPerCategory) << Name(category) << ": too few overlapping pairs";
      const auto [a, b] = generator.Make(category);
      const auto sat =
          CalcPenetration(ConvexPolyhedron::FromShape(a.shape, a.pose), ConvexPolyhedron::FromShape(b.shape, b.pose));
      FclPair fcl(a, b);
      const std::optional<double> fcl_depth = fcl.Depth();
      if (!sat && !fcl_depth) continue;  // not an overlapping pair
      ++tally.compared;
      const std::string where = fmt::format("{} attempt {} (seed {})", Name(category), attempt, kSeed);
      if (!sat) {
        // SAT found a separating axis; FCL claims contact. Only a grazing contact is acceptable.
        ASSERT_LT(*fcl_depth, kHair) << where << ": SAT says apart, FCL depth " << *fcl_depth;
        ++tally.agreed;
        continue;
      }
      const bool agree = fcl_depth && std::abs(*fcl_depth - sat->depth) <= kAgreement;
      const std::string problem = CheckWithoutSat(fcl, *sat, check_rng, !agree);
      ASSERT_EQ(problem, "") << where << ": SAT depth " << sat->depth << ", FCL "
                             << (fcl_depth ? std::to_string(*fcl_depth) : "none");
      if (agree) {
        ++tally.agreed;
        tally.worst_agreed = std::max(tally.worst_agreed, std::abs(*fcl_depth - sat->depth));
      } else {
        ++tally.sat_checked;
        (fcl_depth ? tally.fcl_wrong_depth : tally.fcl_missed)++;
        if (fcl_depth) {
          tally.fcl_deeper = std::max(tally.fcl_deeper, *fcl_depth - sat->depth);
          tally.fcl_shallower = std::max(tally.fcl_shallower, sat->depth - *fcl_depth);
        }
      }
    }
    compared += tally.compared;
    std::cout << fmt::format(
        "{:>26}: {} pairs, {} agree with FCL (worst {:.1e} m); FCL wrong depth {} "
        "(up to {:.1e} m too deep, {:.1e} m too shallow), FCL missed {}; "
        "SAT proven right on all {} disagreements\n",
        Name(category), tally.compared, tally.agreed, tally.worst_agreed, tally.fcl_wrong_depth, tally.fcl_deeper,
        tally.fcl_shallower, tally.fcl_missed, tally.sat_checked);
  }
  EXPECT_GE(compared, 10000);
}

}  // namespace
}  // namespace pilesafe
