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

// Two unit vectors completing u to an orthonormal basis.
std::pair<Eigen::Vector3d, Eigen::Vector3d> Tangents(const Eigen::Vector3d& u) {
  const Eigen::Vector3d t1 =
      (std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(u).normalized();
  return {t1, u.cross(t1)};
}

// The right-hand side the contacts must meet: lift each body's weight (the heaviest
// normalised to 1), no torque about the centroids — six rows per body: force, then
// torque / L — and then one row per bound, in the same unit.
Eigen::VectorXd Lift(const std::vector<Body>& bodies, const std::vector<double>& bounds) {
  double heaviest = 0.0;
  for (const Body& body : bodies) heaviest = std::max(heaviest, body.weight);
  const Eigen::Index rows = 6 * static_cast<Eigen::Index>(bodies.size());
  Eigen::VectorXd lift = Eigen::VectorXd::Zero(rows + static_cast<Eigen::Index>(bounds.size()));
  for (size_t i = 0; i < bodies.size(); ++i) lift(6 * static_cast<Eigen::Index>(i) + 2) = bodies[i].weight / heaviest;
  for (size_t g = 0; g < bounds.size(); ++g) lift(rows + static_cast<Eigen::Index>(g)) = bounds[g] / heaviest;
  return lift;
}

// The row of bound g.
Eigen::Index BoundRow(const std::vector<Body>& bodies, Eigen::Index g) {
  return 6 * static_cast<Eigen::Index>(bodies.size()) + g;
}

// The wrench rows of a force f at `point` on body i: (f, (p − c_i)/L_i × f).
Vector6 WrenchOn(const Body& body, const Eigen::Vector3d& p_W, const Eigen::Vector3d& f) {
  return (Vector6() << f, ((p_W - body.centroid_W) / body.length_scale).cross(f)).finished();
}

// Adds the wrench of force f at `point` to the bodies it pushes (its body, and minus it to
// the reaction), and its normal force to its bound's row.
void AddWrench(const std::vector<Body>& bodies, const ContactPoint& point, const Eigen::Vector3d& f,
               Eigen::Ref<Eigen::VectorXd> wrench) {
  wrench.segment<6>(6 * point.body) += WrenchOn(bodies[point.body], point.p_W, f);
  if (point.reaction >= 0) wrench.segment<6>(6 * point.reaction) -= WrenchOn(bodies[point.reaction], point.p_W, f);
  if (point.bound >= 0) wrench(BoundRow(bodies, point.bound)) += f.dot(point.u_W);
}

// The least-squares solution on the passive columns of A (the caller's set), through the
// Cholesky factor of their Gram matrix: a column joins in O(m k + k²); after columns
// leave, the factor is rebuilt. A column that adds too little outside the others' span is refused; a rebuild
// that meets such a column fails, and the caller goes on by QR.
class PassiveColumns {
 public:
  PassiveColumns(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) : A_(A), b_(b) {}

  // Factors set + {j}; false (and nothing changed) when j is numerically in set's span.
  bool Add(const std::vector<Eigen::Index>& set, Eigen::Index j) {
    const auto a = A_.col(j);
    const Eigen::Index k = static_cast<Eigen::Index>(set.size());
    Eigen::VectorXd cross(k);
    for (Eigen::Index i = 0; i < k; ++i) cross(i) = A_.col(set[i]).dot(a);
    const Eigen::VectorXd l = k ? L_.topLeftCorner(k, k).triangularView<Eigen::Lower>().solve(cross) : cross;
    const double d2 = a.squaredNorm() - l.squaredNorm();
    if (!(d2 > kPivot * a.squaredNorm())) return false;
    if (L_.rows() < k + 1) {  // room for the new row, grown by doubling
      const Eigen::Index room = std::max<Eigen::Index>(2 * L_.rows(), 16);
      Eigen::MatrixXd grown(room, room);
      grown.topLeftCorner(k, k) = L_.topLeftCorner(k, k);
      L_ = std::move(grown);
    }
    L_.block(k, 0, 1, k) = l.transpose();
    L_(k, k) = std::sqrt(d2);
    return true;
  }

  // Factors `set` afresh.
  bool Rebuild(const std::vector<Eigen::Index>& set) {
    const Eigen::Index k = static_cast<Eigen::Index>(set.size());
    Eigen::MatrixXd gram(k, k);
    for (Eigen::Index i = 0; i < k; ++i) {
      for (Eigen::Index c = 0; c <= i; ++c) gram(i, c) = gram(c, i) = A_.col(set[i]).dot(A_.col(set[c]));
    }
    Eigen::LLT<Eigen::MatrixXd> llt(gram);
    if (llt.info() != Eigen::Success) return false;
    L_ = llt.matrixL();
    for (Eigen::Index i = 0; i < k; ++i) {
      if (!(L_(i, i) * L_(i, i) > kPivot * gram(i, i))) return false;
    }
    return true;
  }

  // The solution on `set`, the set last factored.
  Eigen::VectorXd Solve(const std::vector<Eigen::Index>& set) const {
    const Eigen::Index k = static_cast<Eigen::Index>(set.size());
    Eigen::VectorXd rhs(k);
    for (Eigen::Index i = 0; i < k; ++i) rhs(i) = ColumnDotB(set[i]);
    const auto L = L_.topLeftCorner(k, k).triangularView<Eigen::Lower>();
    L.solveInPlace(rhs);
    L.transpose().solveInPlace(rhs);
    return rhs;
  }

 private:
  // A's column j · b, computed once per column.
  double ColumnDotB(Eigen::Index j) const {
    if (std::isnan(column_dot_b_[j])) column_dot_b_[j] = A_.col(j).dot(b_);
    return column_dot_b_[j];
  }

  static constexpr double kPivot = 1e-10;  // least share of a column outside the others' span
  const Eigen::MatrixXd& A_;
  const Eigen::VectorXd& b_;
  mutable std::vector<double> column_dot_b_ =
      std::vector<double>(static_cast<size_t>(A_.cols()), std::numeric_limits<double>::quiet_NaN());
  Eigen::MatrixXd L_;  // the factor in its top-left corner, of the set's size
};

// The `set` columns of A.
Eigen::MatrixXd ColumnsOf(const Eigen::MatrixXd& A, const std::vector<Eigen::Index>& set) {
  Eigen::MatrixXd As(A.rows(), static_cast<Eigen::Index>(set.size()));
  for (size_t k = 0; k < set.size(); ++k) As.col(static_cast<Eigen::Index>(k)) = A.col(set[k]);
  return As;
}

// The same least-squares solution by a rank-revealing QR of the passive columns.
Eigen::VectorXd SolveByQr(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const std::vector<Eigen::Index>& set) {
  return ColumnsOf(A, set).completeOrthogonalDecomposition().solve(b);
}

// Whether column j of A lies outside the span of the `set` columns by more than a share
// kSpan of its norm (by QR, which does not square the condition as the Gram matrix does).
bool OutsideSpanByQr(const Eigen::MatrixXd& A, const std::vector<Eigen::Index>& set, Eigen::Index j) {
  constexpr double kSpan = 1e-9;
  const Eigen::VectorXd a = A.col(j);
  if (set.empty()) return a.norm() > 0.0;
  const Eigen::MatrixXd As = ColumnsOf(A, set);
  return (a - As * As.completeOrthogonalDecomposition().solve(a)).norm() > kSpan * a.norm();
}

// Lawson–Hanson non-negative least squares: argmin ‖A x − b‖ over x ≥ 0. Only the passive
// columns (at most about as many as A has rows) enter the products but one: w = Aᵀ r per
// step, which `price(r, w)` computes (the caller may know a cheaper way than the product).
// The passive problems are solved by an updated Cholesky factor (PassiveColumns), and by
// QR when it cannot be rebuilt or refuses a column that the optimum needs; the final
// passive set is solved by QR, so the answer has QR's accuracy. On a 100-object pile's
// analysis (pilesafe decide) this took the solver from 166,000 passive solves, 72,000 of
// them by QR, to 94,000 by Cholesky.
template <typename Price>
Eigen::VectorXd SolveNnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Price& price) {
  const Eigen::Index n = A.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<unsigned char> passive(n, 0);  // bytes, not std::vector<bool>: read for every column per step
  // Columns that numerically lie in the passive columns' span (in exact arithmetic their
  // w is then 0): passed over until the passive set shrinks, or until nothing else can
  // lower the residual. Adding them to the Cholesky factor made the active set cycle until
  // the iteration limit.
  std::vector<unsigned char> dependent(n, 0);
  PassiveColumns columns(A, b);
  bool cholesky = true;
  std::vector<Eigen::Index> set;  // the passive columns
  Eigen::VectorXd residual = b;   // b − A x
  Eigen::VectorXd w(n);           // Aᵀ residual
  constexpr double kTol = 1e-13;
  for (int outer = 0; outer < 3 * n + 10; ++outer) {
    price(residual, w);
    // The first of the largest w(j) > kTol over the columns neither passive nor passed over.
    Eigen::Index best = -1;
    double best_w = kTol;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double w_j = (passive[j] | dependent[j]) ? -std::numeric_limits<double>::infinity() : w(j);
      if (w_j > best_w) {
        best_w = w_j;
        best = j;
      }
    }
    if (best < 0) {
      // Columns passed over that would still lower the residual: they may not be in the
      // span after all, only ill-conditioned for the factor. Go on by QR, which judges the
      // span without squaring the condition; stopping here left answers in doubt that the
      // 8-sided pyramid proves.
      if (!cholesky) break;
      bool passed_over = false;
      for (Eigen::Index j = 0; j < n; ++j) passed_over = passed_over || (dependent[j] && w(j) > kTol);
      if (!passed_over) break;
      cholesky = false;
      std::fill(dependent.begin(), dependent.end(), false);
      continue;
    }
    if (cholesky ? !columns.Add(set, best) : !OutsideSpanByQr(A, set, best)) {
      dependent[best] = true;
      continue;
    }
    passive[best] = true;
    set.push_back(best);
    for (int inner = 0; inner < 3 * n + 10; ++inner) {
      const Eigen::VectorXd s_set = cholesky ? columns.Solve(set) : SolveByQr(A, b, set);
      if (inner == 0 && !cholesky && s_set(s_set.size() - 1) <= 0) {
        // Numerically, the column that joined does not help (Lawson and Hanson's check):
        // pass it over too, or the set cycles.
        set.pop_back();
        passive[best] = false;
        dependent[best] = true;
        break;
      }
      if ((s_set.array() > 0).all()) {
        for (size_t k = 0; k < set.size(); ++k) x(set[k]) = s_set(k);
        break;
      }
      // Step towards s as far as non-negativity allows, then drop what reached zero.
      double alpha = 1.0;
      for (size_t k = 0; k < set.size(); ++k) {
        if (s_set(k) <= 0) alpha = std::min(alpha, x(set[k]) / (x(set[k]) - s_set(k)));
      }
      std::vector<Eigen::Index> kept;
      for (size_t k = 0; k < set.size(); ++k) {
        x(set[k]) += alpha * (s_set(k) - x(set[k]));
        if (x(set[k]) <= kTol) {
          x(set[k]) = 0.0;
          passive[set[k]] = false;
        } else {
          kept.push_back(set[k]);
        }
      }
      set = std::move(kept);
      std::fill(dependent.begin(), dependent.end(), false);
      cholesky = cholesky && columns.Rebuild(set);
    }
    residual = b;
    for (Eigen::Index j : set) residual -= x(j) * A.col(j);
  }
  if (cholesky && !set.empty()) {
    const Eigen::VectorXd s_set = SolveByQr(A, b, set);
    if ((s_set.array() > 0).all()) {
      for (size_t k = 0; k < set.size(); ++k) x(set[k]) = s_set(k);
    }
  }
  return x;
}

// Non-negative least squares over a friction pyramid with `sides` edges. Inscribed (edges
// on the cone), every force it allows lies in the cone: a zero residual proves rest.
// Circumscribed (faces tangent to the cone), it allows every force the cone does: a
// non-zero residual r = A λ − lift gives, by the NNLS optimality conditions, y = r with
// y·a ≥ 0 for every pyramid edge's wrench a and y·lift = −‖r‖² < 0: a Farkas certificate
// for the exact cones too. A bound's row gets a slack column of its own: the normal forces
// plus the slack meet it.
// Returns true when it decided (and filled `result`).
bool TryPyramid(const std::vector<Body>& bodies, const std::vector<ContactPoint>& points, double mu,
                const std::vector<double>& bounds, int sides, bool circumscribed, EquilibriumResult* result) {
  const double reach = circumscribed ? mu / std::cos(std::numbers::pi / sides) : mu;  // per unit friction_scale
  std::vector<Eigen::Vector3d> generators;
  std::vector<size_t> owner;
  for (size_t i = 0; i < points.size(); ++i) {
    const ContactPoint& point = points[i];
    if (point.normal_only || mu * point.friction_scale == 0.0) {
      generators.push_back(point.u_W);
      owner.push_back(i);
      continue;
    }
    const auto [t1, t2] = Tangents(point.u_W);
    for (int k = 0; k < sides; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / sides;
      generators.push_back(point.u_W + point.friction_scale * reach * (std::cos(angle) * t1 + std::sin(angle) * t2));
      owner.push_back(i);
    }
  }
  const Eigen::VectorXd lift = Lift(bodies, bounds);
  const Eigen::Index edges = static_cast<Eigen::Index>(generators.size());
  const Eigen::Index slacks = static_cast<Eigen::Index>(bounds.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(lift.size(), edges + slacks);
  for (Eigen::Index j = 0; j < edges; ++j) AddWrench(bodies, points[owner[j]], generators[j], A.col(j));
  for (Eigen::Index g = 0; g < slacks; ++g) A(BoundRow(bodies, g), edges + g) = 1.0;
  // Aᵀ r by the points: a force f at p on body i does work f·v on the motion
  // v = r_force + r_torque × (p − c_i)/L_i (minus the reaction's, plus r_g u for a point
  // with bound g), so an edge's entry is the dot product of its generator with its point's
  // v. A column has at most 13 of its 6·bodies + bounds entries non-zero; this takes a few
  // flops per column instead of 6·bodies.
  // The levers (p − c)/L of each point on its body and its reaction, found once.
  const auto lever = [&](int i, const Eigen::Vector3d& p_W) {
    return Eigen::Vector3d((p_W - bodies[i].centroid_W) / bodies[i].length_scale);
  };
  std::vector<Eigen::Vector3d> on_body(points.size()), on_reaction(points.size(), Eigen::Vector3d::Zero());
  for (size_t i = 0; i < points.size(); ++i) {
    on_body[i] = lever(points[i].body, points[i].p_W);
    if (points[i].reaction >= 0) on_reaction[i] = lever(points[i].reaction, points[i].p_W);
  }
  std::vector<Eigen::Vector3d> v(points.size());
  const auto price = [&](const Eigen::VectorXd& r, Eigen::VectorXd& w) {
    for (size_t i = 0; i < points.size(); ++i) {
      const ContactPoint& point = points[i];
      v[i] = r.segment<3>(6 * point.body) + r.segment<3>(6 * point.body + 3).cross(on_body[i]);
      if (point.reaction >= 0) {
        v[i] -= r.segment<3>(6 * point.reaction) + r.segment<3>(6 * point.reaction + 3).cross(on_reaction[i]);
      }
      if (point.bound >= 0) v[i] += r(BoundRow(bodies, point.bound)) * point.u_W;
    }
    for (Eigen::Index j = 0; j < edges; ++j) w(j) = generators[j].dot(v[owner[j]]);
    for (Eigen::Index g = 0; g < slacks; ++g) w(edges + g) = r(BoundRow(bodies, g));
  };
  const Eigen::VectorXd lambda = SolveNnls(A, lift, price);
  // Recompute the wrenches from the forces themselves, not from the solver.
  std::vector<Eigen::Vector3d> forces(points.size(), Eigen::Vector3d::Zero());
  for (Eigen::Index j = 0; j < edges; ++j) forces[owner[j]] += lambda(j) * generators[j];
  Eigen::VectorXd wrench = Eigen::VectorXd::Zero(lift.size());
  for (size_t i = 0; i < points.size(); ++i) AddWrench(bodies, points[i], forces[i], wrench);
  for (Eigen::Index g = 0; g < slacks; ++g) wrench(BoundRow(bodies, g)) += lambda(edges + g);
  const Eigen::VectorXd residual = wrench - lift;
  if (!circumscribed) {
    if (residual.norm() > kRestResidual) return false;
    result->at_rest = true;
    result->forces_W = std::move(forces);
    result->residual = residual.norm();
    return true;
  }
  if (residual.norm() <= kRestResidual) return false;
  if (!IsJointFallCertificate(residual, bodies, points, mu, bounds)) return false;
  result->at_rest = false;
  result->certificate = residual.normalized();
  return true;
}

// The cone condition at one point for a dual vector y; ≥ 0 means v lies in the dual cone.
// The gradient, when asked for, is written to the entries of the point's body and reaction.
double DualSlack(const Eigen::VectorXd& y, const std::vector<Body>& bodies, const ContactPoint& point, double scene_mu,
                 double smoothing, Eigen::VectorXd* gradient) {
  const double mu = scene_mu * point.friction_scale;
  const auto lever = [&](int i) {
    return Eigen::Vector3d((point.p_W - bodies[i].centroid_W) / bodies[i].length_scale);
  };
  const auto motion = [&](int i) {
    return Eigen::Vector3d(y.segment<3>(6 * i) + y.segment<3>(6 * i + 3).cross(lever(i)));
  };
  Eigen::Vector3d v = motion(point.body);
  if (point.reaction >= 0) v -= motion(point.reaction);
  if (point.bound >= 0) v += y(BoundRow(bodies, point.bound)) * point.u_W;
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
  if (gradient) {
    gradient->setZero();
    // ∂(dv·(y_τ × r))/∂y_τ = r × dv
    gradient->segment<6>(6 * point.body) << dv, lever(point.body).cross(dv);
    if (point.reaction >= 0) gradient->segment<6>(6 * point.reaction) << -dv, -lever(point.reaction).cross(dv);
    if (point.bound >= 0) (*gradient)(BoundRow(bodies, point.bound)) = dv.dot(u);
  }
  return slack;
}

struct DualProblem {
  const std::vector<Body>& bodies;
  const std::vector<ContactPoint>& points;
  double mu;
  Eigen::VectorXd lift;
};

// Constraints on y: −slack_i(y) ≤ 0 for every point, then ‖y‖² − 1 ≤ 0.
void DualConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto& problem = *static_cast<const DualProblem*>(data);
  const Eigen::Map<const Eigen::VectorXd> y(x, n);
  Eigen::VectorXd g(n);
  for (unsigned i = 0; i + 1 < m; ++i) {
    result[i] = -DualSlack(y, problem.bodies, problem.points[i], problem.mu, 1e-12, grad ? &g : nullptr);
    if (grad) Eigen::Map<Eigen::VectorXd>(grad + i * n, n) = -g;
  }
  result[m - 1] = y.squaredNorm() - 1.0;
  if (grad) Eigen::Map<Eigen::VectorXd>(grad + (m - 1) * n, n) = 2.0 * y;
}

// Objective y·lift: negative at a certificate.
double DualObjective(unsigned n, const double* x, double* grad, void* data) {
  const auto& lift = static_cast<const DualProblem*>(data)->lift;
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = lift;
  return Eigen::Map<const Eigen::VectorXd>(x, n).dot(lift);
}

// Searches a Farkas certificate on the exact cones: the least y·lift over the unit ball
// with every y in the dual cones, and each bound's entry y_g ≥ 0 (its slack column's
// condition).
bool TryCertificate(const std::vector<Body>& bodies, const std::vector<ContactPoint>& points, double mu,
                    const std::vector<double>& bounds, EquilibriumResult* result) {
  DualProblem problem{bodies, points, mu, Lift(bodies, bounds)};
  const unsigned n = static_cast<unsigned>(problem.lift.size());
  nlopt::opt opt(nlopt::LD_SLSQP, n);
  std::vector<double> lower(n, -1.0);
  std::fill(lower.begin() + BoundRow(bodies, 0), lower.end(), 0.0);
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_min_objective(DualObjective, &problem);
  opt.add_inequality_mconstraint(DualConstraints, &problem, std::vector<double>(points.size() + 1, 1e-14));
  opt.set_xtol_abs(1e-14);
  // Three times the most a found certificate took (docs/decisions/0004-certificate-search-evaluation-cap.md).
  opt.set_maxeval(100);
  Eigen::VectorXd start = -problem.lift;
  start.tail(static_cast<Eigen::Index>(bounds.size())).setZero();
  start.normalize();
  std::vector<double> x(start.data(), start.data() + n);
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // NLopt gives up with an exception on round-off; the point it reached is still checked.
  }
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  if (!IsJointFallCertificate(y, bodies, points, mu, bounds)) return false;
  result->at_rest = false;
  result->certificate = y.normalized();
  return true;
}

std::vector<Body> OneBody(const Eigen::Vector3d& centroid_W, double length_scale) {
  return {Body{centroid_W, length_scale, 1.0}};
}

}  // namespace

bool IsJointFallCertificate(const Eigen::VectorXd& y, const std::vector<Body>& bodies,
                            const std::vector<ContactPoint>& points, double mu, const std::vector<double>& bounds) {
  const Eigen::VectorXd lift = Lift(bodies, bounds);
  if (y.size() != lift.size() || !y.allFinite()) return false;
  if (!(y.dot(lift) < -kCertificateLift * y.norm() * lift.norm())) return false;
  const Eigen::Index slacks = static_cast<Eigen::Index>(bounds.size());
  if (slacks > 0 && y.tail(slacks).minCoeff() < -kCertificateSlack * y.norm()) return false;
  for (const auto& point : points) {
    if (DualSlack(y, bodies, point, mu, 0.0, nullptr) < -kCertificateSlack * y.norm()) return false;
  }
  return true;
}

bool IsFallCertificate(const Vector6& y, const Eigen::Vector3d& centroid_W, double length_scale,
                       const std::vector<ContactPoint>& points, double mu) {
  return IsJointFallCertificate(y, OneBody(centroid_W, length_scale), points, mu);
}

EquilibriumResult CheckJointEquilibrium(const std::vector<Body>& bodies, const std::vector<ContactPoint>& points,
                                        double mu, const std::vector<double>& bounds) {
  EquilibriumResult result;
  if (points.empty()) {
    Eigen::VectorXd weights = Lift(bodies, bounds);  // nothing pushes: everything falls
    weights.tail(static_cast<Eigen::Index>(bounds.size())).setZero();
    result.certificate = -weights.normalized();
    return result;
  }
  // Coarse pyramids first, finer ones near the friction limit, and in the last band (within
  // 0.1 % of μ) a certificate on the exact cones.
  for (int sides : {8, 64}) {
    if (TryPyramid(bodies, points, mu, bounds, sides, false, &result)) return result;
    if (TryPyramid(bodies, points, mu, bounds, sides, true, &result)) return result;
  }
  if (TryCertificate(bodies, points, mu, bounds, &result)) return result;
  result.marginal = true;
  return result;
}

EquilibriumResult CheckEquilibrium(const Eigen::Vector3d& centroid_W, double length_scale,
                                   const std::vector<ContactPoint>& points, double mu) {
  return CheckJointEquilibrium(OneBody(centroid_W, length_scale), points, mu);
}

}  // namespace pilesafe
