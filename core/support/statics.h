#pragma once

#include <vector>

#include <Eigen/Core>

namespace pilesafe {

/// A point where a neighbour can push on the target object.
struct ContactPoint {
  Eigen::Vector3d p_W;       ///< where the force acts, world frame, metres
  Eigen::Vector3d u_W;       ///< unit direction in which the neighbour pushes the target
  bool normal_only = false;  ///< no friction (a (near-)vertical contact plane)
  /// In a joint problem: the body pushed along u, and the body pushed back by the same force
  /// (action = reaction), or −1 when the other side is held where it is.
  int body = 0;
  int reaction = -1;
  double friction_scale = 1.0;  ///< this point's Coulomb coefficient is friction_scale·μ
  /// In a joint problem: the bound (an index into CheckJointEquilibrium's `bounds`) that
  /// this point's normal force counts towards, or −1 when it is unbounded.
  int bound = -1;
};

/// One rigid body of a joint equilibrium (uniform density, weight at the centroid).
struct Body {
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();  ///< world frame, metres
  double length_scale = 1.0;  ///< metres (e.g. the body's size); scales torques for conditioning only
  double weight = 1.0;        ///< in any unit common to all bodies of the problem (e.g. kg)
};

/// Whether the target can rest, and the evidence.
struct EquilibriumResult {
  bool at_rest = false;
  /// Neither proof was found (the case lies within the pyramid's angular error of the
  /// friction limit): `at_rest` is then false, the conservative answer for "does removing Z
  /// let X fall", and callers that need the other side of the doubt say so.
  bool marginal = false;
  /// When at rest: one force per contact point (weight normalised to 1 N; in a joint problem
  /// the heaviest body's), each inside its Coulomb cone, whose sums and torques about the
  /// centroids cancel the weights to `residual`.
  std::vector<Eigen::Vector3d> forces_W;
  double residual = 0.0;
  /// When it falls: a unit y = (y_force, y_torque) with y_force.z < 0 and, at every contact
  /// point, μ‖v_t‖ ≤ v·u (v·u ≥ 0 if normal only) for v = y_force + y_torque × (p − c)/L:
  /// every admissible force then does work y·w ≥ 0 while the weight needs y·w < 0, so by
  /// Farkas' lemma no contact forces can hold it. Check it with IsFallCertificate().
  /// A joint problem has six entries per body, and v is the difference of the body's and
  /// the reaction's; the weights' work Σ w_i y_i,z must be negative.
  Eigen::VectorXd certificate;
};

/// Static equilibrium of a rigid body of uniform density under gravity (0, 0, −g), held by
/// pushing forces at `points`, each inside the Coulomb cone of coefficient `mu` (times the
/// point's friction_scale) about its direction u (or along u only when normal_only). The
/// weight acts at `centroid_W`;
/// `length_scale` (metres, e.g. the body's size) only scales torques for conditioning.
/// Masses cannot change the answer: the problem is homogeneous in the forces.
///
/// "At rest" is proven by forces from an inscribed friction pyramid (non-negative least
/// squares, exact active-set method), "falls" by a Farkas certificate found with NLopt
/// (SLSQP) on the exact cones. Tolerances: residual ≤ kRestResidual (of a unit weight);
/// a certificate needs y_force.z < −kCertificateLift·‖y‖ and must meet every cone
/// condition to within kCertificateSlack·‖y‖ (exactly degenerate cases, such as pushes
/// that are all horizontal, have zero slack).
EquilibriumResult CheckEquilibrium(const Eigen::Vector3d& centroid_W, double length_scale,
                                   const std::vector<ContactPoint>& points, double mu);

/// Whether `y` proves that no admissible forces at `points` hold the body (see above).
bool IsFallCertificate(const Eigen::Matrix<double, 6, 1>& y, const Eigen::Vector3d& centroid_W, double length_scale,
                       const std::vector<ContactPoint>& points, double mu);

/// Static equilibrium of several bodies at once: each must balance its weight with the
/// forces at the points that push it, and a point between two bodies of the problem pushes
/// both, in opposite directions (`body`, `reaction`), so that a neighbour's push is bounded
/// by what its own equilibrium allows. A push from outside the problem (reaction −1) is
/// unbounded unless it counts towards one of `bounds`: the normal forces of the points with
/// bound g sum to at most bounds[g] (in the bodies' weight unit). Same friction model,
/// proofs and tolerances as CheckEquilibrium; the residual is in units of the heaviest
/// body's weight. Here masses matter: only their ratios do.
///
/// The certificate then has six entries per body and one per bound, y_g ≥ 0: each point
/// with bound g meets μ‖v_t‖ ≤ v·u + y_g, and Σ w_i y_i,z + Σ y_g bounds[g] must be
/// negative.
/// @pre bodies is not empty; every point's body (and reaction, if ≥ 0) indexes bodies, and
/// its bound (if ≥ 0) indexes bounds, which are ≥ 0.
EquilibriumResult CheckJointEquilibrium(const std::vector<Body>& bodies, const std::vector<ContactPoint>& points,
                                        double mu, const std::vector<double>& bounds = {});

/// Whether `y` (six entries per body, one per bound) proves that no admissible forces hold
/// the bodies.
bool IsJointFallCertificate(const Eigen::VectorXd& y, const std::vector<Body>& bodies,
                            const std::vector<ContactPoint>& points, double mu, const std::vector<double>& bounds = {});

constexpr double kRestResidual = 1e-9;
constexpr double kCertificateSlack = 1e-12;
constexpr double kCertificateLift = 1e-9;

}  // namespace pilesafe
