#include "core/support/statics.h"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "tests/common/test_helpers.h"

namespace pilesafe {
namespace {

using test::VectorsNear;

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

// The four corners of a w × w square centred at (x, y, z), pushed along u.
std::vector<ContactPoint> Square(double x, double y, double z, double w, const Eigen::Vector3d& u = kUp) {
  std::vector<ContactPoint> points;
  for (double dx : {-w / 2, w / 2}) {
    for (double dy : {-w / 2, w / 2}) points.push_back({Eigen::Vector3d(x + dx, y + dy, z), u, false});
  }
  return points;
}

// Forces of an "at rest" answer are admissible and hold the weight.
void ExpectValidForces(const EquilibriumResult& r, const Eigen::Vector3d& c, double L,
                       const std::vector<ContactPoint>& points, double mu) {
  ASSERT_TRUE(r.at_rest);
  ASSERT_EQ(r.forces_W.size(), points.size());
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& f = r.forces_W[i];
    const double along = f.dot(points[i].u_W);
    const double across = (f - along * points[i].u_W).norm();
    EXPECT_GE(along, -1e-12) << "pushes, never pulls";
    EXPECT_LE(across, (points[i].normal_only ? 0.0 : mu * points[i].friction_scale) * along + 1e-12)
        << "inside its cone";
    force += f;
    torque += ((points[i].p_W - c) / L).cross(f);
  }
  EXPECT_TRUE(VectorsNear(force, kUp, 1e-8));
  EXPECT_TRUE(VectorsNear(torque, Eigen::Vector3d::Zero(), 1e-8));
}

TEST(StaticsTest, BoxOnTheFloorRests) {
  const Eigen::Vector3d c(0, 0, 0.1);
  const auto points = Square(0, 0, 0, 0.4);
  const auto r = CheckEquilibrium(c, 0.3, points, 0.5);
  ExpectValidForces(r, c, 0.3, points, 0.5);
  EXPECT_FALSE(r.marginal);
}

TEST(StaticsTest, CentroidBeyondTheSupportFalls) {
  const Eigen::Vector3d c(0.5, 0, 0.1);
  const auto points = Square(0, 0, 0, 0.4);  // support spans x in [-0.2, 0.2]
  const auto r = CheckEquilibrium(c, 0.3, points, 0.8);
  EXPECT_FALSE(r.at_rest);
  EXPECT_FALSE(r.marginal);
  EXPECT_TRUE(IsFallCertificate(r.certificate, c, 0.3, points, 0.8));
}

TEST(StaticsTest, SlopeHoldsOnlyUpToTheFrictionAngle) {
  const double mu = 0.5;  // friction angle atan(0.5) = 26.6°
  for (double degrees : {0.0, 10.0, 20.0, 25.0, 28.0, 35.0, 60.0}) {
    SCOPED_TRACE(::testing::Message() << degrees << "°");
    const double angle = degrees * std::numbers::pi / 180.0;
    const Eigen::Vector3d n(-std::sin(angle), 0, std::cos(angle));  // slope normal
    const Eigen::Vector3d c = 0.1 * n;
    auto points = Square(0, 0, 0, 0.3);
    for (auto& p : points) {
      p.p_W = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).inverse() * p.p_W;
      p.u_W = n;
    }
    const auto r = CheckEquilibrium(c, 0.2, points, mu);
    EXPECT_FALSE(r.marginal);
    if (std::tan(angle) <= mu) {
      ExpectValidForces(r, c, 0.2, points, mu);
    } else {
      EXPECT_FALSE(r.at_rest);
      EXPECT_TRUE(IsFallCertificate(r.certificate, c, 0.2, points, mu));
    }
  }
}

// A box on a slope, steepness given as tan(angle) / mu, tilted about an axis turned by
// `turn` about z: π/64 puts the downhill direction between the edges of the 64-sided
// pyramids, where the inscribed one falls short of the cone, 0 on an edge, where the
// circumscribed one reaches past it.
EquilibriumResult OnSlope(double ratio_to_friction_limit, double mu, double turn, std::vector<ContactPoint>* points,
                          Eigen::Vector3d* c) {
  const double angle = std::atan(ratio_to_friction_limit * mu);
  const Eigen::Vector3d axis = Eigen::AngleAxisd(turn, kUp) * Eigen::Vector3d::UnitY();
  const Eigen::AngleAxisd tilt(-angle, axis);
  const Eigen::Vector3d n = tilt * kUp;
  *c = 0.1 * n;
  *points = Square(0, 0, 0, 0.3);
  for (auto& p : *points) {
    p.p_W = tilt * p.p_W;
    p.u_W = n;
  }
  return CheckEquilibrium(*c, 0.2, *points, mu);
}

TEST(StaticsTest, JustPastTheFrictionLimitIsProvenOnTheExactCone) {
  // Within the finest pyramid's gap (0.12 %), downhill on an edge: only the certificate on
  // the exact cone (NLopt's SLSQP) decides.
  std::vector<ContactPoint> points;
  Eigen::Vector3d c;
  const auto r = OnSlope(1.0005, 0.5, 0.0, &points, &c);
  EXPECT_FALSE(r.at_rest);
  EXPECT_FALSE(r.marginal);
  EXPECT_TRUE(IsFallCertificate(r.certificate, c, 0.2, points, 0.5));
}

TEST(StaticsTest, JustShortOfTheFrictionLimitIsMarginalNotAtRest) {
  // Rest holds, but only a pyramid finer than 64 sides could show it: said to be in doubt,
  // with the conservative answer.
  std::vector<ContactPoint> points;
  Eigen::Vector3d c;
  const auto r = OnSlope(0.9995, 0.5, std::numbers::pi / 64, &points, &c);
  EXPECT_TRUE(r.marginal);
  EXPECT_FALSE(r.at_rest);
  const auto clear = OnSlope(0.99, 0.5, std::numbers::pi / 64, &points, &c);
  EXPECT_TRUE(clear.at_rest);
  EXPECT_FALSE(clear.marginal);
}

TEST(StaticsTest, RestIsProvenWhereTheCholeskyFactorRefusesANeededColumn) {
  // A box of a generated pile (box, 100 objects, seed 3) wedged between neighbours: of its
  // 13 contact points 8 push normal only, several nearly on one line. The non-negative
  // least squares' Cholesky factor refuses a column it needs as ill-conditioned; the
  // solver used to stop there, short of the optimum, and every stage up to the exact
  // cone's certificate left the answer in doubt. It now goes on by QR and proves rest at
  // the first, 8-sided pyramid.
  const Eigen::Vector3d c(-2.7642415671936305, 0.95436274533389076, 1.0446037332990461);
  const double L = 0.63407774184963106;
  const std::vector<ContactPoint> points = {
      {{-2.9509741413271069, 1.1760001306515817, 1.4932536835140033}, {-0, -1, -0}, true, 0, -1, 1.0},
      {{-3.1536571840422871, 1.1760001306515817, 0.75389527150245872}, {-0, -1, -0}, true, 0, -1, 1.0},
      {{-2.5775091069653366, 1.1760001306515817, 0.59595367860331971}, {-0, -1, -0}, true, 0, -1, 1.0},
      {{-2.3748260642501569, 1.1760001306515817, 1.3353120906148641}, {-0, -1, -0}, true, 0, -1, 1.0},
      {{-2.7144460597448381, 0.73272546004921091, 0.63349284517537974},
       {-1.294961885007168e-08, 0.99999999999978573, 6.5442330386564276e-07},
       true,
       0,
       -1,
       0.5},
      {{-2.7144455931651392, 0.73272525142611589, 0.95228207510979135},
       {-1.294961885007168e-08, 0.99999999999978573, 6.5442330386564276e-07},
       true,
       0,
       -1,
       0.5},
      {{-2.9924329990035679, 0.73272401854625968, 0.70969348991015191},
       {0.25582515213578538, 0.25232201817772182, 0.93321331467002955},
       false,
       0,
       -1,
       0.5},
      {{-3.153657006970306, 1.0847914463673158, 0.75389525417152259},
       {0.96951526110869057, 1.9137521636097992e-07, -0.24503093371513487},
       false,
       0,
       -1,
       0.5},
      {{-3.1536569165023263, 0.73272522936464801, 0.75389533715426393},
       {0.96951526110869057, 1.9137521636097992e-07, -0.24503093371513487},
       false,
       0,
       -1,
       0.5},
      {{-3.0482005869289241, 0.99531086985113859, 1.1385853409299156},
       {0.96441868694084454, 1.855050544459237e-07, -0.26437964422258953},
       false,
       0,
       -1,
       0.5},
      {{-3.0311139085450427, 0.73272536621710282, 1.2009148870214112},
       {0.96441868694084454, 1.855050544459237e-07, -0.26437964422258953},
       false,
       0,
       -1,
       0.5},
      {{-2.5588045362239975, 0.73272558145555855, 1.3857469219811911},
       {-6.0773189311785605e-07, 0.9999999999986674, -1.5152563689093373e-06},
       true,
       0,
       -1,
       0.5},
      {{-2.5588046865805998, 0.73272492464433059, 0.95228156915299045},
       {-6.0773189311785605e-07, 0.9999999999986674, -1.5152563689093373e-06},
       true,
       0,
       -1,
       0.5},
  };
  const auto r = CheckEquilibrium(c, L, points, 0.8);
  EXPECT_FALSE(r.marginal);
  ExpectValidForces(r, c, L, points, 0.8);
}

TEST(StaticsTest, VerticalContactsAloneHoldNothing) {
  // Squeezed between two vertical planes that carry normal force only.
  std::vector<ContactPoint> points;
  for (double z : {-0.1, 0.1}) {
    points.push_back({Eigen::Vector3d(-0.2, 0, z), Eigen::Vector3d::UnitX(), true});
    points.push_back({Eigen::Vector3d(0.2, 0, z), -Eigen::Vector3d::UnitX(), true});
  }
  const auto r = CheckEquilibrium(Eigen::Vector3d::Zero(), 0.3, points, 0.8);
  EXPECT_FALSE(r.at_rest);
  EXPECT_TRUE(IsFallCertificate(r.certificate, Eigen::Vector3d::Zero(), 0.3, points, 0.8));
  // The same with friction: the squeeze can hold it.
  for (auto& p : points) p.normal_only = false;
  ExpectValidForces(CheckEquilibrium(Eigen::Vector3d::Zero(), 0.3, points, 0.8), Eigen::Vector3d::Zero(), 0.3, points,
                    0.8);
}

TEST(StaticsTest, NoContactsFalls) {
  const auto r = CheckEquilibrium(Eigen::Vector3d::Zero(), 1.0, {}, 0.5);
  EXPECT_FALSE(r.at_rest);
  EXPECT_TRUE(IsFallCertificate(r.certificate, Eigen::Vector3d::Zero(), 1.0, {}, 0.5));
}

TEST(StaticsTest, CertificateCheckRejectsAWrongOne) {
  const Eigen::Vector3d c(0, 0, 0.1);
  const auto points = Square(0, 0, 0, 0.4);
  Eigen::Matrix<double, 6, 1> y;
  y << 0, 0, -1, 0, 0, 0;
  EXPECT_FALSE(IsFallCertificate(y, c, 0.3, points, 0.5)) << "a box on the floor does not fall";
  y << 0, 0, 0, 0, 0, 0;
  EXPECT_FALSE(IsFallCertificate(y, c, 0.3, points, 0.5)) << "zero proves nothing";
}

// Random contact sets: every answer carries its proof, and doubt is rare.
TEST(StaticsTest, EveryRandomAnswerIsProven) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(-1, 1);
  int marginal = 0, rest = 0, falls = 0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE(::testing::Message() << "trial " << trial << " (seed 20261213)");
    const Eigen::Vector3d c(0.3 * u(rng), 0.3 * u(rng), 0.2);
    std::vector<ContactPoint> points;
    const int contacts = 1 + trial % 4;
    for (int k = 0; k < contacts; ++k) {
      const Eigen::Vector3d n = Eigen::Vector3d(0.6 * u(rng), 0.6 * u(rng), u(rng) > -0.5 ? 1.0 : 0.0).normalized();
      const Eigen::Vector3d center(0.4 * u(rng), 0.4 * u(rng), 0.2 * u(rng));
      const int corners = 1 + (trial / 4) % 4;
      for (int j = 0; j < corners; ++j) {
        points.push_back({center + 0.1 * Eigen::Vector3d(u(rng), u(rng), 0), n, std::abs(n.z()) < 0.01});
      }
    }
    const double mu = 0.2 + 0.6 * (u(rng) + 1) / 2;
    const auto r = CheckEquilibrium(c, 0.3, points, mu);
    if (r.marginal) {
      ++marginal;
    } else if (r.at_rest) {
      ++rest;
      ExpectValidForces(r, c, 0.3, points, mu);
    } else {
      ++falls;
      EXPECT_TRUE(IsFallCertificate(r.certificate, c, 0.3, points, mu));
    }
  }
  std::cout << rest << " at rest, " << falls << " fall, " << marginal << " marginal of " << trials << "\n";
  EXPECT_GT(rest, trials / 10);
  EXPECT_GT(falls, trials / 10);
  EXPECT_LE(marginal, trials / 50);
}

// The forces of a joint "at rest" answer are admissible and hold every body, each point
// pushing its body along u and its reaction back.
// The normal forces of the points with bound g sum to at most bounds[g].
void ExpectValidJointForces(const EquilibriumResult& r, const std::vector<Body>& bodies,
                            const std::vector<ContactPoint>& points, double mu,
                            const std::vector<double>& bounds = {}) {
  ASSERT_TRUE(r.at_rest);
  ASSERT_EQ(r.forces_W.size(), points.size());
  double heaviest = 0.0;
  for (const auto& b : bodies) heaviest = std::max(heaviest, b.weight);
  std::vector<Eigen::Vector3d> force(bodies.size(), Eigen::Vector3d::Zero()), torque(force);
  std::vector<double> bounded(bounds.size(), 0.0);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& f = r.forces_W[i];
    const double along = f.dot(points[i].u_W);
    if (points[i].bound >= 0) bounded[points[i].bound] += along;
    EXPECT_GE(along, -1e-12);
    EXPECT_LE((f - along * points[i].u_W).norm(),
              (points[i].normal_only ? 0.0 : mu * points[i].friction_scale) * along + 1e-12);
    for (const auto& [body, sign] : {std::pair{points[i].body, 1.0}, std::pair{points[i].reaction, -1.0}}) {
      if (body < 0) continue;
      force[body] += sign * f;
      torque[body] += sign * ((points[i].p_W - bodies[body].centroid_W) / bodies[body].length_scale).cross(f);
    }
  }
  for (size_t b = 0; b < bodies.size(); ++b) {
    EXPECT_TRUE(VectorsNear(force[b], bodies[b].weight / heaviest * kUp, 1e-8)) << "body " << b;
    EXPECT_TRUE(VectorsNear(torque[b], Eigen::Vector3d::Zero(), 1e-8)) << "body " << b;
  }
  for (size_t g = 0; g < bounds.size(); ++g) EXPECT_LE(bounded[g], bounds[g] / heaviest + 1e-8) << "bound " << g;
}

// A board (body 0) stands on one floor point and leans its top on the vertical face of a
// box (body 1) standing on the floor: the board needs a horizontal push of 0.15 of its
// weight from the box, which the box gives only if it is heavy enough not to tip over its
// far edge (0.75 of the board's weight) or slide (0.3 at μ = 0.5).
std::vector<ContactPoint> BoardOnBox() {
  std::vector<ContactPoint> points;
  points.push_back({Eigen::Vector3d(0, 0, 0), kUp, false, 0, -1});                          // board on the floor
  points.push_back({Eigen::Vector3d(0.3, 0, 1.0), -Eigen::Vector3d::UnitX(), true, 0, 1});  // box pushes the board
  for (auto p : Square(0.5, 0, 0, 0.4)) {
    p.body = 1;
    points.push_back(p);  // box on the floor
  }
  return points;
}

std::vector<Body> BoardAndBox(double box_weight) {
  return {Body{Eigen::Vector3d(0.15, 0, 0.5), 0.5, 1.0}, Body{Eigen::Vector3d(0.5, 0, 0.5), 0.5, box_weight}};
}

TEST(StaticsTest, JointEquilibriumBoundsTheNeighboursPush) {
  const auto points = BoardOnBox();
  // Alone, with the box held, the board rests.
  std::vector<ContactPoint> board_alone(points.begin(), points.begin() + 2);
  board_alone[1].reaction = -1;
  ExpectValidForces(CheckEquilibrium(Eigen::Vector3d(0.15, 0, 0.5), 0.5, board_alone, 0.5),
                    Eigen::Vector3d(0.15, 0, 0.5), 0.5, board_alone, 0.5);
  for (double box_weight : {0.5, 0.7, 0.8, 2.0}) {
    SCOPED_TRACE(::testing::Message() << "box weight " << box_weight);
    const auto bodies = BoardAndBox(box_weight);
    const auto r = CheckJointEquilibrium(bodies, points, 0.5);
    EXPECT_FALSE(r.marginal);
    if (box_weight >= 0.75) {
      ExpectValidJointForces(r, bodies, points, 0.5);
    } else {
      EXPECT_FALSE(r.at_rest) << "the box tips over, and the board with it";
      EXPECT_TRUE(IsJointFallCertificate(r.certificate, bodies, points, 0.5));
    }
  }
}

// A bar of weight 2 on one point 0.1 m right of its centroid, pressed down 0.2 m right of
// it by an object outside the problem: it rests only if that object presses with 2 (the
// support then carries 4), so a bound on the press below 2 lets it tip. (Normal forces
// only: friction at the two points could form a couple.)
TEST(StaticsTest, ABoundOnAHeldPushDecidesWhetherItHolds) {
  const std::vector<Body> bar = {Body{Eigen::Vector3d::Zero(), 0.3, 2.0}};
  std::vector<ContactPoint> points;
  points.push_back({Eigen::Vector3d(0.1, 0, -0.05), kUp, true, 0, -1});
  points.push_back({Eigen::Vector3d(0.2, 0, 0.05), -kUp, true, 0, -1, 1.0, 0});
  auto unbounded = points;
  unbounded[1].bound = -1;
  ExpectValidJointForces(CheckJointEquilibrium(bar, unbounded, 0.5), bar, unbounded, 0.5);
  for (double bound : {3.0, 2.1, 1.9, 0.5}) {
    SCOPED_TRACE(::testing::Message() << "bound " << bound);
    const auto r = CheckJointEquilibrium(bar, points, 0.5, {bound});
    EXPECT_FALSE(r.marginal);
    if (bound > 2.0) {
      ExpectValidJointForces(r, bar, points, 0.5, {bound});
    } else {
      ASSERT_FALSE(r.at_rest) << "it tips about its support";
      EXPECT_TRUE(IsJointFallCertificate(r.certificate, bar, points, 0.5, {bound}));
      EXPECT_FALSE(IsJointFallCertificate(r.certificate, bar, points, 0.5, {2.1})) << "no proof where it rests";
    }
  }
}

TEST(StaticsTest, JointEquilibriumOfOneBodyIsTheSingleCheck) {
  const Eigen::Vector3d c(0.05, 0, 0.1);
  const auto points = Square(0, 0, 0, 0.4);
  const auto joint = CheckJointEquilibrium({Body{c, 0.3, 42.0}}, points, 0.5);
  const auto single = CheckEquilibrium(c, 0.3, points, 0.5);
  ASSERT_TRUE(joint.at_rest);
  ASSERT_TRUE(single.at_rest);
  for (size_t i = 0; i < points.size(); ++i) EXPECT_TRUE(VectorsNear(joint.forces_W[i], single.forces_W[i], 1e-12));
}

TEST(StaticsTest, FrictionScaleNarrowsOnePointsCone) {
  // A box on a 20° slope at μ = 0.5 rests (tan 20° = 0.36); with its contacts' friction
  // halved (0.25) it slides.
  const double angle = 20.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d n(-std::sin(angle), 0, std::cos(angle));
  auto points = Square(0, 0, 0, 0.3);
  for (auto& p : points) {
    p.p_W = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).inverse() * p.p_W;
    p.u_W = n;
  }
  ExpectValidForces(CheckEquilibrium(0.1 * n, 0.2, points, 0.5), 0.1 * n, 0.2, points, 0.5);
  for (auto& p : points) p.friction_scale = 0.5;
  const auto r = CheckEquilibrium(0.1 * n, 0.2, points, 0.5);
  EXPECT_FALSE(r.at_rest);
  EXPECT_TRUE(IsFallCertificate(r.certificate, 0.1 * n, 0.2, points, 0.5));
}

// Random joint problems of two or three bodies: every answer carries its proof.
TEST(StaticsTest, EveryRandomJointAnswerIsProven) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> u(-1, 1);
  int marginal = 0, rest = 0, falls = 0, bounded_rest = 0, bounded_falls = 0;
  const int trials = 300;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE(::testing::Message() << "trial " << trial << " (seed 20261214)");
    std::vector<Body> bodies;
    const int count = 2 + trial % 2;
    for (int b = 0; b < count; ++b) {
      bodies.push_back({Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.2 + 0.4 * b), 0.3, 1.0 + 0.9 * u(rng)});
    }
    std::vector<ContactPoint> points;
    for (int b = 0; b < count; ++b) {
      // Each body on the floor or on the one below, sometimes touching another from the side.
      const int below = b == 0 ? -1 : b - 1;
      const Eigen::Vector3d n = Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 1.0).normalized();
      const Eigen::Vector3d base = bodies[b].centroid_W + Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), -0.2);
      for (int j = 0; j < 3 + trial % 3; ++j) {
        points.push_back({base + Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 0), n, false, b, below});
      }
      if (u(rng) > 0) {
        const Eigen::Vector3d h = Eigen::Vector3d(u(rng), u(rng), 0.2 * u(rng)).normalized();
        points.push_back({bodies[b].centroid_W + 0.2 * h, -h, std::abs(h.z()) < 0.01, b, (b + 1) % count});
      }
    }
    std::vector<double> bounds;
    if (trial % 4 == 3) {
      // An object outside the problem presses on the top body, up to a bound.
      const Body& top = bodies.back();
      const Eigen::Vector3d n = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), -1.0).normalized();
      for (int j = 0; j < 2; ++j) {
        points.push_back(
            {top.centroid_W + Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 0.2), n, false, count - 1, -1, 1.0, 0});
      }
      bounds.push_back(top.weight * (1 + u(rng)));
    }
    const double mu = 0.4 + 0.4 * (u(rng) + 1) / 2;
    const auto r = CheckJointEquilibrium(bodies, points, mu, bounds);
    if (r.marginal) {
      ++marginal;
    } else if (r.at_rest) {
      ++rest;
      bounded_rest += !bounds.empty();
      ExpectValidJointForces(r, bodies, points, mu, bounds);
    } else {
      ++falls;
      bounded_falls += !bounds.empty();
      EXPECT_TRUE(IsJointFallCertificate(r.certificate, bodies, points, mu, bounds));
    }
  }
  std::cout << rest << " at rest (" << bounded_rest << " bounded), " << falls << " fall (" << bounded_falls
            << " bounded), " << marginal << " marginal of " << trials << "\n";
  EXPECT_GT(rest, trials / 10);
  EXPECT_GT(falls, trials / 10);
  EXPECT_LE(marginal, trials / 50);
  EXPECT_GT(bounded_rest, trials / 40) << "bounded problems of both outcomes";
  EXPECT_GT(bounded_falls, trials / 40);
}

}  // namespace
}  // namespace pilesafe
