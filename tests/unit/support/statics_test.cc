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
    EXPECT_LE(across, (points[i].normal_only ? 0.0 : mu) * along + 1e-12) << "inside its cone";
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
// π/64 about z so that the downhill direction lies between the edges of the pyramids.
EquilibriumResult OnSlope(double ratio_to_friction_limit, double mu, std::vector<ContactPoint>* points,
                          Eigen::Vector3d* c) {
  const double angle = std::atan(ratio_to_friction_limit * mu);
  const Eigen::Vector3d axis = Eigen::AngleAxisd(std::numbers::pi / 64, kUp) * Eigen::Vector3d::UnitY();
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
  // Within the finest pyramid's gap (0.12 %): only the certificate on the exact cone decides.
  std::vector<ContactPoint> points;
  Eigen::Vector3d c;
  const auto r = OnSlope(1.0005, 0.5, &points, &c);
  EXPECT_FALSE(r.at_rest);
  EXPECT_FALSE(r.marginal);
  EXPECT_TRUE(IsFallCertificate(r.certificate, c, 0.2, points, 0.5));
}

TEST(StaticsTest, JustShortOfTheFrictionLimitIsMarginalNotAtRest) {
  // Rest holds, but only a pyramid finer than 64 sides could show it: said to be in doubt,
  // with the conservative answer.
  std::vector<ContactPoint> points;
  Eigen::Vector3d c;
  const auto r = OnSlope(0.9995, 0.5, &points, &c);
  EXPECT_TRUE(r.marginal);
  EXPECT_FALSE(r.at_rest);
  const auto clear = OnSlope(0.99, 0.5, &points, &c);
  EXPECT_TRUE(clear.at_rest);
  EXPECT_FALSE(clear.marginal);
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
  ExpectValidForces(CheckEquilibrium(Eigen::Vector3d::Zero(), 0.3, points, 0.8), Eigen::Vector3d::Zero(), 0.3,
                    points, 0.8);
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

}  // namespace
}  // namespace pilesafe
