#include "core/support/statics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Dense>
#include <nlopt.hpp>

namespace pilesafe {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// Unit wrench that the contacts must supply: lift the unit weight, no torque about the centroid.
const Vector6 kLift = (Vector6() << 0, 0, 1, 0, 0, 0).finished();

// Two unit vectors completing u to an orthonormal basis.
std::pair<Eigen::Vector3d, Eigen::Vector3d> Tangents(const Eigen::Vector3d& u) {
  const Eigen::Vector3d t1 =
      (std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(u).normalized();
  return {t1, u.cross(t1)};
}

// Lawson–Hanson non-negative least squares: argmin ‖A x − b‖ over x ≥ 0.
Eigen::VectorXd SolveNnls(const Eigen::MatrixXd& A, const Vector6& b) {
  const Eigen::Index n = A.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(n, false);
  constexpr double kTol = 1e-13;
  for (int outer = 0; outer < 3 * n + 10; ++outer) {
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!passive[j] && w(j) > kTol && (best < 0 || w(j) > w(best))) best = j;
    }
    if (best < 0) break;
    passive[best] = true;
    for (int inner = 0; inner < 3 * n + 10; ++inner) {
      std::vector<Eigen::Index> set;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (passive[j]) set.push_back(j);
      }
      Eigen::MatrixXd As(A.rows(), static_cast<Eigen::Index>(set.size()));
      for (size_t k = 0; k < set.size(); ++k) As.col(k) = A.col(set[k]);
      const Eigen::VectorXd s_set = As.completeOrthogonalDecomposition().solve(b);
      if ((s_set.array() > 0).all()) {
        x.setZero();
        for (size_t k = 0; k < set.size(); ++k) x(set[k]) = s_set(k);
        break;
      }
      // Step towards s as far as non-negativity allows, then drop what reached zero.
      double alpha = 1.0;
      for (size_t k = 0; k < set.size(); ++k) {
        if (s_set(k) <= 0) alpha = std::min(alpha, x(set[k]) / (x(set[k]) - s_set(k)));
      }
      for (size_t k = 0; k < set.size(); ++k) {
        x(set[k]) += alpha * (s_set(k) - x(set[k]));
        if (x(set[k]) <= kTol) {
          x(set[k]) = 0.0;
          passive[set[k]] = false;
        }
      }
    }
  }
  return x;
}

// Non-negative least squares over a friction pyramid with `sides` edges. Inscribed (edges
// on the cone), every force it allows lies in the cone: a zero residual proves rest.
// Circumscribed (faces tangent to the cone), it allows every force the cone does: a
// non-zero residual r = A λ − lift gives, by the NNLS optimality conditions, y = r with
// y·a ≥ 0 for every pyramid edge's wrench a and y·lift = −‖r‖² < 0: a Farkas certificate
// for the exact cones too.
// Returns true when it decided (and filled `result`).
bool TryPyramid(const Eigen::Vector3d& c, double L, const std::vector<ContactPoint>& points, double mu,
                int sides, bool circumscribed, EquilibriumResult* result) {
  const double reach = circumscribed ? mu / std::cos(std::numbers::pi / sides) : mu;
  std::vector<Eigen::Vector3d> generators;
  std::vector<size_t> owner;
  for (size_t i = 0; i < points.size(); ++i) {
    const ContactPoint& point = points[i];
    if (point.normal_only || mu == 0.0) {
      generators.push_back(point.u_W);
      owner.push_back(i);
      continue;
    }
    const auto [t1, t2] = Tangents(point.u_W);
    for (int k = 0; k < sides; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / sides;
      generators.push_back(point.u_W + reach * (std::cos(angle) * t1 + std::sin(angle) * t2));
      owner.push_back(i);
    }
  }
  Eigen::MatrixXd A(6, static_cast<Eigen::Index>(generators.size()));
  for (size_t j = 0; j < generators.size(); ++j) {
    const Eigen::Vector3d r = (points[owner[j]].p_W - c) / L;
    A.col(j) << generators[j], r.cross(generators[j]);
  }
  const Eigen::VectorXd lambda = SolveNnls(A, kLift);
  // Recompute the wrench from the forces themselves, not from the solver.
  std::vector<Eigen::Vector3d> forces(points.size(), Eigen::Vector3d::Zero());
  for (size_t j = 0; j < generators.size(); ++j) forces[owner[j]] += lambda(j) * generators[j];
  Vector6 wrench = Vector6::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    wrench.head<3>() += forces[i];
    wrench.tail<3>() += ((points[i].p_W - c) / L).cross(forces[i]);
  }
  const Vector6 residual = wrench - kLift;
  if (!circumscribed) {
    if (residual.norm() > kRestResidual) return false;
    result->at_rest = true;
    result->forces_W = std::move(forces);
    result->residual = residual.norm();
    return true;
  }
  if (residual.norm() <= kRestResidual) return false;
  if (!IsFallCertificate(residual, c, L, points, mu)) return false;
  result->at_rest = false;
  result->certificate = residual.normalized();
  return true;
}

// The cone condition at one point for a dual vector y; ≥ 0 means v lies in the dual cone.
double DualSlack(const Vector6& y, const Eigen::Vector3d& c, double L, const ContactPoint& point, double mu,
                 double smoothing, Eigen::Matrix<double, 6, 1>* gradient) {
  const Eigen::Vector3d r = (point.p_W - c) / L;
  const Eigen::Vector3d v = y.head<3>() + y.tail<3>().cross(r);
  const Eigen::Vector3d& u = point.u_W;
  const double along = v.dot(u);
  double slack = along;
  Eigen::Vector3d dv = u;  // ∂slack/∂v
  if (!point.normal_only && mu > 0.0) {
    const Eigen::Vector3d tangential = v - along * u;
    const double norm = std::sqrt(tangential.squaredNorm() + smoothing * smoothing);
    slack -= mu * norm;
    dv -= mu * tangential / norm;
  }
  if (gradient) *gradient << dv, r.cross(dv);  // ∂(dv·(y_τ × r))/∂y_τ = r × dv
  return slack;
}

struct DualProblem {
  const Eigen::Vector3d& c;
  double L;
  const std::vector<ContactPoint>& points;
  double mu;
};

// Constraints on y ∈ R⁶: −slack_i(y) ≤ 0 for every point, then ‖y‖² − 1 ≤ 0.
void DualConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto& problem = *static_cast<const DualProblem*>(data);
  const Vector6 y = Eigen::Map<const Vector6>(x);
  for (unsigned i = 0; i + 1 < m; ++i) {
    Vector6 g;
    result[i] = -DualSlack(y, problem.c, problem.L, problem.points[i], problem.mu, 1e-12, &g);
    if (grad) Eigen::Map<Vector6>(grad + i * n) = -g;
  }
  result[m - 1] = y.squaredNorm() - 1.0;
  if (grad) Eigen::Map<Vector6>(grad + (m - 1) * n) = 2.0 * y;
}

// Objective y·lift = y_z: negative at a certificate.
double DualObjective(unsigned, const double* x, double* grad, void*) {
  if (grad) {
    std::fill(grad, grad + 6, 0.0);
    grad[2] = 1.0;
  }
  return x[2];
}

// Searches a Farkas certificate on the exact cones: the least y·lift over the unit ball
// with every y in the dual cones.
bool TryCertificate(const Eigen::Vector3d& c, double L, const std::vector<ContactPoint>& points, double mu,
                    EquilibriumResult* result) {
  DualProblem problem{c, L, points, mu};
  nlopt::opt opt(nlopt::LD_SLSQP, 6);
  opt.set_lower_bounds(std::vector<double>(6, -1.0));
  opt.set_upper_bounds(std::vector<double>(6, 1.0));
  opt.set_min_objective(DualObjective, nullptr);
  opt.add_inequality_mconstraint(DualConstraints, &problem, std::vector<double>(points.size() + 1, 1e-14));
  opt.set_xtol_abs(1e-14);
  opt.set_maxeval(500);
  std::vector<double> x = {0, 0, -1, 0, 0, 0};
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // NLopt gives up with an exception on round-off; the point it reached is still checked.
  }
  const Vector6 y = Eigen::Map<const Vector6>(x.data());
  if (!IsFallCertificate(y, c, L, points, mu)) return false;
  result->at_rest = false;
  result->certificate = y.normalized();
  return true;
}

}  // namespace

bool IsFallCertificate(const Vector6& y, const Eigen::Vector3d& centroid_W, double length_scale,
                       const std::vector<ContactPoint>& points, double mu) {
  if (!y.allFinite() || !(y(2) < -kCertificateLift * y.norm())) return false;
  for (const auto& point : points) {
    if (DualSlack(y, centroid_W, length_scale, point, mu, 0.0, nullptr) < -kCertificateSlack * y.norm()) {
      return false;
    }
  }
  return true;
}

EquilibriumResult CheckEquilibrium(const Eigen::Vector3d& centroid_W, double length_scale,
                                   const std::vector<ContactPoint>& points, double mu) {
  EquilibriumResult result;
  if (points.empty()) {
    result.certificate << 0, 0, -1, 0, 0, 0;  // nothing pushes: it falls
    return result;
  }
  // Coarse pyramids first, finer ones near the friction limit, and in the last band (within
  // 0.1 % of μ) a certificate on the exact cones.
  for (int sides : {8, 64}) {
    if (TryPyramid(centroid_W, length_scale, points, mu, sides, false, &result)) return result;
    if (TryPyramid(centroid_W, length_scale, points, mu, sides, true, &result)) return result;
  }
  if (TryCertificate(centroid_W, length_scale, points, mu, &result)) return result;
  result.marginal = true;
  return result;
}

}  // namespace pilesafe
